// Sessions in SQLite: the tables of schema versions 2 to 4 (server/store/schema.cc).
#include "server/session/session_journal.h"

#include <sqlite3.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

namespace odori::session {
namespace {

using nlohmann::json;
using store::Statement;

}  // namespace

std::string DigestText(std::uint64_t digest) {
  // By hand: it is written once per journaled score, and snprintf parses its format each time.
  std::string text(16, '0');
  for (std::size_t i = 16; i-- > 0; digest >>= 4) text[i] = "0123456789abcdef"[digest & 0xf];
  return text;
}

Result<void> SessionJournal::CreateSession(const std::string& id, const std::string& space,
                                           const SessionConfig& config) {
  Statement s(db_->handle(), "INSERT INTO session (id, space, config) VALUES (?, ?, ?)");
  if (!s.ok()) return db_->Failure("create session");
  s.Bind(1, id).Bind(2, space).Bind(3, ConfigToJson(config));
  if (!s.Run()) return db_->Failure("create session " + id);
  return {};
}

Result<void> SessionJournal::Append(const std::string& session, const JournalEntry& e) {
  if (!append_.ok())
    append_ = Statement(db_->handle(),
                        "INSERT INTO session_command (session, ordinal, command, last_seq, digest) "
                        "VALUES (?, ?, ?, ?, ?)");
  if (!append_.ok()) return db_->Failure("journal");
  append_.Bind(1, session)
      .Bind(2, e.ordinal)
      .Bind(3, CommandToJson(e.command))
      .Bind(4, e.last_seq)
      .Bind(5, DigestText(e.digest));
  if (!append_.Run())
    return db_->Failure("journal command " + std::to_string(e.ordinal) + " of " + session);
  return {};
}

Result<void> SessionJournal::CreateInvitation(const Invitation& i) {
  Statement s(db_->handle(),
              "INSERT INTO invitation (id, session, name, token_hash, created_at) VALUES (?, ?, ?, "
              "?, COALESCE(NULLIF(?, ''), strftime('%Y-%m-%dT%H:%M:%fZ', 'now')))");
  if (!s.ok()) return db_->Failure("create invitation");
  s.Bind(1, i.id).Bind(2, i.session).Bind(3, i.name).Bind(4, i.token_hash).Bind(5, i.created_at);
  if (!s.Run()) return db_->Failure("create invitation for " + i.session);
  return {};
}

Result<bool> SessionJournal::RevokeInvitation(const std::string& session, const std::string& id) {
  Statement s(db_->handle(),
              "UPDATE invitation SET revoked_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') "
              "WHERE id = ? AND session = ? AND revoked_at IS NULL");
  if (!s.ok()) return db_->Failure("revoke invitation");
  s.Bind(1, id).Bind(2, session);
  if (!s.Run()) return db_->Failure("revoke invitation " + id);
  return sqlite3_changes(db_->handle()) > 0;
}

Result<std::vector<std::string>> SessionJournal::SessionIds() {
  Statement s(db_->handle(), "SELECT id FROM session ORDER BY created_at, id");
  if (!s.ok()) return db_->Failure("list sessions");
  std::vector<std::string> ids;
  int rc;
  while ((rc = s.Step()) == SQLITE_ROW) ids.push_back(s.Text(0));
  if (rc != SQLITE_DONE) return db_->Failure("list sessions");
  return ids;
}

Result<std::optional<StoredSession>> SessionJournal::LoadSession(const std::string& id) {
  StoredSession out;
  {
    Statement s(db_->handle(), "SELECT space, config, created_at FROM session WHERE id = ?");
    if (!s.ok()) return db_->Failure("load session");
    s.Bind(1, id);
    const int rc = s.Step();
    if (rc == SQLITE_DONE) return std::optional<StoredSession>{};
    if (rc != SQLITE_ROW) return db_->Failure("load session " + id);
    out.id = id;
    out.space = s.Text(0);
    auto config = ConfigFromJson(s.Text(1));
    if (!config.ok())
      return Fail(db_->path() + ", session " + id,
                  config.error().where + " " + config.error().message);
    out.config = std::move(*config);
    out.created_at = s.Text(2);
  }
  Statement s(db_->handle(),
              "SELECT ordinal, command, last_seq, digest, at FROM session_command "
              "WHERE session = ? ORDER BY ordinal");
  if (!s.ok()) return db_->Failure("load journal");
  s.Bind(1, id);
  int rc;
  while ((rc = s.Step()) == SQLITE_ROW) {
    JournalEntry e;
    e.ordinal = s.Int(0);
    const std::string where =
        db_->path() + ", session " + id + " command " + std::to_string(e.ordinal);
    if (e.ordinal != static_cast<std::int64_t>(out.commands.size()) + 1)
      return Fail(where, "is out of sequence (a command before it is missing)");
    auto command = CommandFromJson(s.Text(1));
    if (!command.ok()) return Fail(where, command.error().where + " " + command.error().message);
    e.command = std::move(*command);
    e.last_seq = s.Int(2);
    e.digest = std::strtoull(s.Text(3).c_str(), nullptr, 16);
    e.at = s.Text(4);
    out.commands.push_back(std::move(e));
  }
  if (rc != SQLITE_DONE) return db_->Failure("load journal of " + id);
  return std::optional<StoredSession>(std::move(out));
}

Result<std::vector<Invitation>> SessionJournal::Invitations() {
  Statement s(db_->handle(),
              "SELECT id, session, name, token_hash, revoked_at IS NOT NULL, created_at "
              "FROM invitation ORDER BY created_at, id");
  if (!s.ok()) return db_->Failure("load invitations");
  std::vector<Invitation> out;
  int rc;
  while ((rc = s.Step()) == SQLITE_ROW)
    out.push_back({s.Text(0), s.Text(1), s.Text(2), s.Text(3), s.Int(4) != 0, s.Text(5)});
  if (rc != SQLITE_DONE) return db_->Failure("load invitations");
  return out;
}

Result<std::vector<RawScore>> SessionJournal::Scores(const std::string& session) {
  // A score is journaled once it is accepted, and only then: the journal's score commands are
  // the session's raw scores, in the order they were committed. They are read a few hundred
  // rows at a time, each batch copied out of a read transaction of its own before it is
  // parsed: a long session's take a second to parse, and a reader that long keeps the writer
  // from rewinding the WAL (its full checkpoint waits for readers, and commits wait for it).
  constexpr int kRowsPerRead = 500;
  struct Row {
    std::int64_t ordinal;
    std::string command, at;
  };
  std::vector<RawScore> out;
  std::vector<Row> rows;
  std::int64_t after = -1;
  do {
    rows.clear();
    {
      Statement s(db_->handle(),
                  "SELECT ordinal, command, at FROM session_command WHERE session = ? AND "
                  "ordinal > ? ORDER BY ordinal LIMIT ?");
      if (!s.ok()) return db_->Failure("load scores");
      s.Bind(1, session).Bind(2, after).Bind(3, std::int64_t{kRowsPerRead});
      int rc;
      while ((rc = s.Step()) == SQLITE_ROW) rows.push_back({s.Int(0), s.Text(1), s.Text(2)});
      if (rc != SQLITE_DONE) return db_->Failure("load scores of " + session);
    }
    for (Row& row : rows) {
      after = row.ordinal;
      const auto where = [&] {
        return db_->path() + ", session " + session + " command " + std::to_string(row.ordinal);
      };
      auto command = CommandFromJson(row.command);
      if (!command.ok())
        return Fail(where(), command.error().where + " " + command.error().message);
      auto* score = std::get_if<ScoreCommand>(&*command);
      if (!score) continue;
      const std::optional<int> generation = GenerationOfCandidate(score->score.candidate);
      if (!generation)
        return Fail(where(),
                    "scores '" + score->score.candidate + "', which is not a candidate id");
      out.push_back({*generation, std::move(score->score.score_id), std::move(score->evaluator),
                     std::move(score->score.candidate), std::move(score->score.scores),
                     std::move(score->score.comment), std::move(row.at),
                     std::move(score->score.revises)});
    }
  } while (rows.size() == static_cast<std::size_t>(kRowsPerRead));
  return out;
}

}  // namespace odori::session
