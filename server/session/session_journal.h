#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/result.h"
#include "protocol/messages.h"
#include "server/session/session_command.h"
#include "server/store/sqlite_database.h"

namespace odori::session {

/// One journaled command with the state after it.
struct JournalEntry {
  std::int64_t ordinal = 0;  ///< 1, 2, ... per session
  Command command;
  std::int64_t last_seq = 0;  ///< the session's last event seq after it
  std::uint64_t digest = 0;   ///< SessionEngine::Digest() after it
  std::string at;             ///< when it was committed (UTC, ISO 8601)
};

/// A session as stored: what the operator asked for and every command since.
struct StoredSession {
  std::string id;
  std::string space;
  SessionConfig config;
  std::string created_at;
  std::vector<JournalEntry> commands;
};

/// An evaluator's invitation. The token itself is never stored, only its hash.
struct Invitation {
  std::string id;  ///< also the evaluator's id in the session
  std::string session;
  std::string name;
  std::string token_hash;
  bool revoked = false;
  std::string created_at;  ///< when it was made (UTC, ISO 8601); empty: the database's now
};

/// A raw score as received, for export: read back from its journaled command.
struct RawScore {
  int generation = 0;
  std::string score_id;
  std::string evaluator;
  std::string candidate;
  std::vector<std::pair<std::string, int>> scores;
  std::string comment;
  std::string at;
  std::string revises;  ///< the score_id of the earlier version this one revised, if any
};

/// Sessions, their command journal, raw scores and invitations in the odori database. Writes
/// join the caller's open transaction (Database::Begin), so a command and its journal entry are
/// committed together or not at all. One thread at a time.
class SessionJournal {
 public:
  explicit SessionJournal(std::shared_ptr<store::Database> db) : db_(std::move(db)) {}

  /// Error if the id is taken.
  Result<void> CreateSession(const std::string& id, const std::string& space,
                             const SessionConfig& config);
  /// Appends the entry; Error if its ordinal is not the next one.
  Result<void> Append(const std::string& session, const JournalEntry& entry);
  Result<void> CreateInvitation(const Invitation& invitation);
  /// False if the session has no such invitation (or it was revoked already).
  Result<bool> RevokeInvitation(const std::string& session, const std::string& id);

  Result<std::vector<std::string>> SessionIds();
  /// nullopt if there is no such session.
  Result<std::optional<StoredSession>> LoadSession(const std::string& id);
  Result<std::vector<Invitation>> Invitations();
  /// Every score the session accepted, in commit order, from its journal.
  Result<std::vector<RawScore>> Scores(const std::string& session);

  [[nodiscard]] store::Database& database() { return *db_; }

 private:
  std::shared_ptr<store::Database> db_;
  store::Statement append_;
};

/// The digest as the journal writes it (16 hex digits) and back.
std::string DigestText(std::uint64_t digest);

}  // namespace odori::session
