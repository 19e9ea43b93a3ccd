#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/result.h"
#include "server/service/completion_queue.h"
#include "server/service/event_fanout.h"
#include "server/service/loaded_spaces.h"
#include "server/service/metrics.h"
#include "server/session/session_command.h"
#include "server/session/session_engine.h"
#include "server/session/session_journal.h"
#include "server/space/space_store.h"
#include "server/store/commit_queue.h"
#include "server/store/sqlite_database.h"

namespace odori::service {

/// A session being served: its engine, every event it has emitted (seq i at index i - 1), how
/// far they are durable, and who listens.
struct LiveSession {
  std::string id;
  std::string space_name;
  LoadedSpace* space = nullptr;
  std::unique_ptr<session::SessionEngine> engine;
  std::vector<session::SessionEvent> events;
  std::int64_t durable_seq = 0;
  std::int64_t ordinal = 0;  ///< the last journaled command's
  Subscribers subscribers;
  /// Set by the writer when one of this session's writes failed: later ones must not land after
  /// the gap, and the session is rebuilt from what is durable. A rebuilt session has a flag of
  /// its own, so the flag also tells it from the session it replaced.
  std::shared_ptr<std::atomic<bool>> poisoned = std::make_shared<std::atomic<bool>>(false);
};

/// What became of a change carried out on a session, once it is durable.
struct Durable {
  /// The session its events went out to; null when it is gone or was rebuilt meanwhile. Valid
  /// only while the completion runs.
  LiveSession* session = nullptr;
  bool generation_started = false;  ///< a generation.started event was among them
};

/// The sessions the server serves, and their journal: rebuilt from it at start (each command's
/// digest checked), each command carried out on its engine and journaled through the group
/// commit (with the postures or routine a finished session leaves in the space), its events
/// published to the connections that listen only once durable, and a session whose write failed
/// rebuilt from what is durable. Service thread only: what finishes on the writer comes back
/// through the completion queue.
class SessionHost {
 public:
  /// Once a change is durable, or could not be stored (then the session has been rebuilt from
  /// its journal, or dropped if it cannot be); on the service thread.
  using Done = std::function<void(Result<Durable>)>;

  /// Reads on `read_db` (the service thread's connection, `spaces` reads through it too) and
  /// writes on `write_db` (the writer's, with `write_spaces` on it).
  SessionHost(std::shared_ptr<store::Database> read_db, std::shared_ptr<store::Database> write_db,
              std::unique_ptr<space::SpaceStore> write_spaces, LoadedSpaces& spaces,
              CompletionQueue& completions, Metrics& metrics);
  /// Everything submitted is written first.
  ~SessionHost();
  SessionHost(const SessionHost&) = delete;
  SessionHost& operator=(const SessionHost&) = delete;

  /// Rebuilds every stored session from its journal; those that cannot be rebuilt are left out
  /// (recovery_problems() says why). Error only when the journal cannot be read at all.
  Result<void> Recover();
  /// The stored sessions that could not be rebuilt, with why (they are not served).
  [[nodiscard]] const std::vector<Error>& recovery_problems() const { return problems_; }
  /// Every stored invitation, revoked ones included.
  Result<std::vector<session::Invitation>> StoredInvitations() {
    return read_journal_->Invitations();
  }

  [[nodiscard]] LiveSession* Find(const std::string& id) {
    auto it = sessions_.find(id);
    return it == sessions_.end() ? nullptr : it->second.get();
  }
  [[nodiscard]] const std::map<std::string, std::unique_ptr<LiveSession>>& sessions() const {
    return sessions_;
  }
  /// An id no session has ("s<n>", counting on from the stored ones).
  std::string NewSessionId();

  /// Serves a session just created (its engine fresh, nothing journaled yet) and stores it;
  /// `done` once it is durable, or with the Error that kept it from being stored (it is then
  /// no longer served).
  void Open(std::unique_ptr<LiveSession> session, std::function<void(Result<void>)> done);
  /// Carries out a command on the session: a refusal changes nothing and is returned at once;
  /// otherwise the command is journaled and `done` runs once it is durable (its events
  /// published by then) or could not be stored. A command that changes nothing (a score sent
  /// again) is durable once everything before it is. A RevokeCommand stores the invitation's
  /// revocation in the same write.
  std::optional<session::Refusal> Execute(LiveSession& session, session::Command command,
                                          Done done);

  /// Stores an invitation, or a session's invitation revoked (Error if it was already);
  /// `done` on the service thread once durable.
  void StoreInvitation(session::Invitation invitation, std::function<void(Result<void>)> done);
  void StoreRevocation(std::string session, std::string invite,
                       std::function<void(Result<void>)> done);
  /// A session as stored (nullopt if it is not).
  Result<std::optional<session::StoredSession>> Stored(const std::string& id) {
    return read_journal_->LoadSession(id);
  }

  /// Before serving: the first session's id, after creating one (started, on the first space,
  /// its free limbs evolving) when there is none. For demonstrations.
  Result<std::string> EnsureDemoSession();
  /// Before serving: stores an invitation at once.
  Result<void> StoreInvitationNow(const session::Invitation& invitation) {
    return read_journal_->CreateInvitation(invitation);
  }

  /// Blocks until everything submitted is durable (the caller then runs what was posted).
  void Flush() { commits_->Flush(); }
  [[nodiscard]] store::CommitQueue::Stats commit_stats() const { return commits_->stats(); }

 private:
  Result<std::unique_ptr<LiveSession>> Rebuild(const session::StoredSession& stored);
  /// Sends the session's events up to `through` to its listeners; whether a generation started.
  bool Publish(LiveSession& session, std::int64_t through);
  /// Serves what is durable of a session whose write failed.
  void RebuildAfterFailure(const std::string& id);
  /// What a finished session leaves in the space's DN: its last generation's best three.
  std::vector<space::Posture> BestPostures(LiveSession& session);
  /// What a finished routine session leaves in the space's DC: its best routine.
  std::vector<space::Routine> BestRoutines(LiveSession& session);

  std::shared_ptr<store::Database> read_db_;
  std::unique_ptr<session::SessionJournal> read_journal_;
  std::unique_ptr<space::SpaceStore> write_spaces_;         ///< writer thread only
  std::unique_ptr<session::SessionJournal> write_journal_;  ///< writer thread only
  std::unique_ptr<store::CommitQueue> commits_;             ///< owns the writer's connection
  LoadedSpaces& spaces_;
  CompletionQueue& completions_;
  Metrics& metrics_;
  std::map<std::string, std::unique_ptr<LiveSession>> sessions_;
  std::vector<Error> problems_;
  int next_session_ = 1;
};

}  // namespace odori::service
