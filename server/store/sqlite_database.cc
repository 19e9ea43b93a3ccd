// The only place that opens sqlite3 connections: identification, pragmas, migrations,
// nested transactions and the statement wrapper the stores share.
#include "server/store/sqlite_database.h"

#include <sqlite3.h>

#include "server/store/schema.h"

namespace odori::store {
namespace {

// 'odor' : marks a file as an odori database.
constexpr int kApplicationId = 0x6f646f72;

// Reads one integer pragma; false if the file cannot be read as a database.
bool ReadPragma(sqlite3* db, const char* pragma, int* value) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, pragma, -1, &s, nullptr) != SQLITE_OK) return false;
  const bool ok = sqlite3_step(s) == SQLITE_ROW;
  if (ok) *value = sqlite3_column_int(s, 0);
  sqlite3_finalize(s);
  return ok;
}

}  // namespace

int SchemaVersion() { return static_cast<int>(Migrations().size()); }

Statement::Statement(sqlite3* db, const char* sql) {
  if (sqlite3_prepare_v3(db, sql, -1, SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr) != SQLITE_OK)
    stmt_ = nullptr;
}
Statement::~Statement() { sqlite3_finalize(stmt_); }
Statement& Statement::Bind(int i, std::int64_t v) {
  sqlite3_bind_int64(stmt_, i, v);
  return *this;
}
Statement& Statement::Bind(int i, double v) {
  sqlite3_bind_double(stmt_, i, v);
  return *this;
}
Statement& Statement::Bind(int i, std::string_view v) {
  sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  return *this;
}
Statement& Statement::BindBlob(int i, const void* data, std::size_t bytes) {
  sqlite3_bind_blob(stmt_, i, data, static_cast<int>(bytes), SQLITE_STATIC);
  return *this;
}
Statement& Statement::BindNull(int i) {
  sqlite3_bind_null(stmt_, i);
  return *this;
}
int Statement::Step() { return stmt_ ? sqlite3_step(stmt_) : SQLITE_MISUSE; }
bool Statement::Run() {
  const int rc = Step();
  Reset();
  return rc == SQLITE_DONE;
}
void Statement::Reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}
std::int64_t Statement::Int(int c) const { return sqlite3_column_int64(stmt_, c); }
double Statement::Real(int c) const { return sqlite3_column_double(stmt_, c); }
bool Statement::IsNull(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }
std::string Statement::Text(int c) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, c));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c))) : "";
}
std::pair<const void*, std::size_t> Statement::Blob(int c) const {
  const void* p = sqlite3_column_blob(stmt_, c);
  return {p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c))};
}

Database::~Database() {
  begins_.clear();  // statements go before their connection
  commits_.clear();
  sqlite3_close_v2(db_);
}

Result<void> Database::StepTransactionStatement(bool begin, int at) {
  std::vector<Statement>& cache = begin ? begins_ : commits_;
  const char* what = begin ? "begin transaction" : "commit";
  const auto i = static_cast<std::size_t>(at);
  if (cache.size() <= i) cache.resize(i + 1);
  if (!cache[i].ok()) {
    const std::string sql = at == 0 ? (begin ? "BEGIN IMMEDIATE" : "COMMIT")
                                    : (begin ? "SAVEPOINT nested" : "RELEASE nested") +
                                          std::to_string(at);
    cache[i] = Statement(db_, sql.c_str());
    if (!cache[i].ok()) return Failure(what);
  }
  const int rc = cache[i].Step();
  Error failed = rc == SQLITE_DONE ? Error{} : Failure(what);
  cache[i].Reset();
  if (rc != SQLITE_DONE) return failed;
  return {};
}

Result<void> Database::Exec(const char* sql, const std::string& what) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    std::string text = message ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    return Fail(path_, what + ": " + text);
  }
  return {};
}

Error Database::Failure(const std::string& what) const {
  return Fail(path_, what + ": " + sqlite3_errmsg(db_));
}

std::int64_t Database::LastInsertId() const { return sqlite3_last_insert_rowid(db_); }

Result<void> Database::TakeOverCheckpoints() {
  ODORI_TRY(Exec("PRAGMA wal_autocheckpoint = 0", "turn off automatic checkpoints"));
  sqlite3_wal_hook(
      db_,
      [](void* self, sqlite3*, const char*, int pages) {
        static_cast<Database*>(self)->wal_pages_ = pages;
        return SQLITE_OK;
      },
      this);
  return {};
}

Result<void> Database::Checkpoint(bool every_frame) {
  if (sqlite3_wal_checkpoint_v2(db_, nullptr,
                                every_frame ? SQLITE_CHECKPOINT_FULL : SQLITE_CHECKPOINT_PASSIVE,
                                nullptr, nullptr) != SQLITE_OK)
    return Failure("checkpoint");
  return {};
}

Result<void> Database::Begin() {
  ODORI_TRY(StepTransactionStatement(true, depth_));
  ++depth_;
  return {};
}

Result<void> Database::Commit() {
  ODORI_TRY(StepTransactionStatement(false, depth_ - 1));  // if it fails, still open
  --depth_;
  return {};
}

void Database::Rollback() {
  if (depth_ == 0) return;
  --depth_;
  const std::string sql = depth_ == 0 ? "ROLLBACK"
                                      : "ROLLBACK TO nested" + std::to_string(depth_) +
                                            "; RELEASE nested" + std::to_string(depth_);
  sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr);
}

Result<std::shared_ptr<Database>> Database::Open(const std::filesystem::path& path) {
  const std::string file = path.string();
  sqlite3* raw = nullptr;
  const int rc =
      sqlite3_open_v2(file.c_str(), &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  std::shared_ptr<Database> db(new Database(raw, file));
  if (rc != SQLITE_OK)
    return Fail(file, std::string("cannot open database: ") +
                          (raw ? sqlite3_errmsg(raw) : sqlite3_errstr(rc)));
  sqlite3_extended_result_codes(raw, 1);
  sqlite3_busy_timeout(raw, 5000);

  // Identify the file before changing anything in it.
  const int latest = SchemaVersion();
  int app_id = 0, version = 0, tables = 0;
  if (!ReadPragma(raw, "PRAGMA application_id", &app_id) ||
      !ReadPragma(raw, "PRAGMA user_version", &version) ||
      !ReadPragma(raw, "SELECT count(*) FROM sqlite_schema", &tables))
    return Fail(file, std::string("not a readable odori database (") + sqlite3_errmsg(raw) +
                          "); the file was left untouched");
  if (tables > 0 && app_id != kApplicationId)
    return Fail(file, "not an odori database (another application's SQLite file); left untouched");
  if (version > latest)
    return Fail(file, "database schema version " + std::to_string(version) +
                          " is newer than this odori supports (" + std::to_string(latest) +
                          "); upgrade odori. The file was left untouched");

  ODORI_TRY(db->Exec("PRAGMA journal_mode = WAL", "enable WAL"));
  // An acknowledged write survives a power cut: the WAL is synced at every commit.
  ODORI_TRY(db->Exec("PRAGMA synchronous = FULL", "set synchronous"));
  ODORI_TRY(db->Exec("PRAGMA foreign_keys = ON", "enable foreign keys"));
  // Reads go through the OS page cache directly, and a 64 MiB page cache holds a large space's
  // hot pages: lookups by id are memory accesses, not read() calls.
  ODORI_TRY(db->Exec("PRAGMA mmap_size = 1073741824", "enable memory-mapped reads"));
  ODORI_TRY(db->Exec("PRAGMA cache_size = -262144", "size the page cache"));
  // Migrate one version at a time, each in its own transaction.
  for (int v = version; v < latest; ++v) {
    const std::string bump = "PRAGMA user_version = " + std::to_string(v + 1) +
                             "; PRAGMA application_id = " + std::to_string(kApplicationId) + ";";
    auto migrate = [&]() -> Result<void> {
      ODORI_TRY(db->Exec(Migrations()[v], "migrate schema to version " + std::to_string(v + 1)));
      return db->Exec(bump.c_str(), "record schema version");
    };
    ODORI_TRY(InTransaction(*db, migrate));
  }
  return db;
}

}  // namespace odori::store
