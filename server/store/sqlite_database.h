#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/result.h"

struct sqlite3;
struct sqlite3_stmt;

namespace odori::store {

/// The schema version this build writes; a database with a newer one is refused untouched.
int SchemaVersion();

/// RAII owner of a prepared statement. A statement that failed to prepare is !ok(); every
/// other call on it is then a no-op returning an error code.
class Statement {
 public:
  Statement() = default;
  Statement(sqlite3* db, const char* sql);
  ~Statement();
  Statement(Statement&& o) noexcept : stmt_(std::exchange(o.stmt_, nullptr)) {}
  Statement& operator=(Statement&& o) noexcept {
    std::swap(stmt_, o.stmt_);
    return *this;
  }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  [[nodiscard]] bool ok() const { return stmt_ != nullptr; }
  Statement& Bind(int i, std::int64_t v);
  Statement& Bind(int i, double v);
  Statement& Bind(int i, std::string_view v);
  /// The bytes must outlive the next Step().
  Statement& BindBlob(int i, const void* data, std::size_t bytes);
  Statement& BindNull(int i);
  /// SQLITE_ROW, SQLITE_DONE or an error code.
  int Step();
  /// Steps a statement that returns no rows; false on an error.
  bool Run();
  void Reset();
  [[nodiscard]] std::int64_t Int(int c) const;
  [[nodiscard]] double Real(int c) const;
  [[nodiscard]] bool IsNull(int c) const;
  [[nodiscard]] std::string Text(int c) const;
  [[nodiscard]] std::pair<const void*, std::size_t> Blob(int c) const;

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

/// One connection to an odori SQLite database: WAL journal, foreign keys on, full sync, the
/// schema migrated to SchemaVersion(). Transactions nest (the outermost is BEGIN IMMEDIATE, inner
/// ones are savepoints), so a store's all-or-nothing write can join a caller's transaction.
/// Not for concurrent use: one thread at a time.
class Database {
 public:
  /// Opens (creating if absent). A file that is not an SQLite database, belongs to another
  /// application, is damaged, or has a newer schema gives an Error and is left as it was.
  static Result<std::shared_ptr<Database>> Open(const std::filesystem::path& path);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  [[nodiscard]] sqlite3* handle() const { return db_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  /// Runs SQL without results; the Error names `what` and SQLite's message.
  Result<void> Exec(const char* sql, const std::string& what);
  /// An Error naming `what`, the file and SQLite's last message.
  [[nodiscard]] Error Failure(const std::string& what) const;
  /// The rowid the last INSERT made.
  [[nodiscard]] std::int64_t LastInsertId() const;

  /// Stops SQLite from checkpointing inside commits (a checkpoint then runs elsewhere, with
  /// Checkpoint(), so that no commit waits for one) and starts counting the WAL's pages.
  Result<void> TakeOverCheckpoints();
  /// Pages in the WAL after the last commit on this connection (after TakeOverCheckpoints).
  [[nodiscard]] int wal_pages() const { return wal_pages_; }
  /// Copies what the WAL holds into the database file without blocking writers (PASSIVE); with
  /// `every_frame`, waits (through the busy timeout) for another checkpoint and for readers of
  /// older snapshots, so that every frame is copied and the next write can rewind the WAL (FULL).
  Result<void> Checkpoint(bool every_frame = false);

  Result<void> Begin();
  Result<void> Commit();
  /// Undoes the innermost open transaction.
  void Rollback();
  [[nodiscard]] int depth() const { return depth_; }

 private:
  Database(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  /// Begins (or ends) a transaction at depth `at` with a statement prepared once per depth: a
  /// group commit opens and closes a savepoint per write, and parsing those statements each
  /// time was a tenth of its work.
  Result<void> StepTransactionStatement(bool begin, int at);
  sqlite3* db_;
  std::string path_;
  /// By depth: BEGIN IMMEDIATE or SAVEPOINT nestedN; COMMIT or RELEASE nestedN.
  std::vector<Statement> begins_, commits_;
  int depth_ = 0;
  int wal_pages_ = 0;
};

/// Runs `body` (returning Result<T>) inside a transaction: committed if it succeeds, rolled back
/// (nothing written) if it or the commit fails.
template <class F>
auto InTransaction(Database& db, F&& body) -> decltype(body()) {
  if (auto b = db.Begin(); !b.ok()) return b.error();
  auto result = body();
  if (!result.ok()) {
    db.Rollback();
    return result;
  }
  if (auto c = db.Commit(); !c.ok()) {
    db.Rollback();
    return c.error();
  }
  return result;
}

}  // namespace odori::store
