#include "server/service/session_host.h"

#include <algorithm>
#include <cstdlib>
#include <utility>

#include "server/evolve/network_scorer.h"
#include "server/service/candidate_images.h"
#include "server/session/routine_rounds.h"
#include "server/session/session_replay.h"

namespace odori::service {

using session::SessionEvent;

SessionHost::SessionHost(std::shared_ptr<store::Database> read_db,
                         std::shared_ptr<store::Database> write_db,
                         std::unique_ptr<space::SpaceStore> write_spaces, LoadedSpaces& spaces,
                         CompletionQueue& completions, Metrics& metrics)
    : read_db_(std::move(read_db)),
      read_journal_(std::make_unique<session::SessionJournal>(read_db_)),
      write_spaces_(std::move(write_spaces)),
      write_journal_(std::make_unique<session::SessionJournal>(write_db)),
      commits_(std::make_unique<store::CommitQueue>(write_db)),
      spaces_(spaces),
      completions_(completions),
      metrics_(metrics) {}

SessionHost::~SessionHost() {
  commits_.reset();  // everything submitted is written first
}

Result<std::unique_ptr<LiveSession>> SessionHost::Rebuild(const session::StoredSession& stored) {
  const std::string where = "session " + stored.id;
  auto space = spaces_.Named(stored.space);
  if (!space.ok()) return Fail(where, space.error().message);
  ODORI_ASSIGN_OR_RETURN(screen, spaces_.ScreenFor(**space, stored.config));
  ODORI_ASSIGN_OR_RETURN(
      scorer, evolve::ScorerForSession(*(*space)->space, (*space)->robot->model, stored.config));
  ODORI_ASSIGN_OR_RETURN(
      replayed, session::Replay(stored, *(*space)->space, std::move(screen), std::move(scorer)));
  auto s = std::make_unique<LiveSession>();
  s->id = stored.id;
  s->space_name = stored.space;
  s->space = *space;
  s->engine = std::make_unique<session::SessionEngine>(std::move(replayed.engine));
  s->events = std::move(replayed.events);
  AddImageUrls(s->id, MediaOf(s->engine->config()), &s->events);
  s->ordinal = static_cast<std::int64_t>(stored.commands.size());
  s->durable_seq = s->engine->last_seq();
  return s;
}

Result<void> SessionHost::Recover() {
  ODORI_ASSIGN_OR_RETURN(ids, read_journal_->SessionIds());
  for (const std::string& id : ids) {
    if (id.size() > 1 && id[0] == 's')
      next_session_ = std::max(next_session_, std::atoi(id.c_str() + 1) + 1);
    ODORI_ASSIGN_OR_RETURN(stored, read_journal_->LoadSession(id));
    if (!stored) continue;
    auto live = Rebuild(*stored);
    if (!live.ok()) {
      problems_.push_back(live.error());
      continue;
    }
    sessions_[id] = std::move(*live);
  }
  return {};
}

std::string SessionHost::NewSessionId() {
  std::string id;
  do id = "s" + std::to_string(next_session_++);
  while (sessions_.count(id));
  return id;
}

void SessionHost::Open(std::unique_ptr<LiveSession> session,
                       std::function<void(Result<void>)> done) {
  const std::string id = session->id;
  const std::string space_name = session->space_name;
  const session::SessionConfig stored = session->engine->config();
  auto poisoned = session->poisoned;
  sessions_[id] = std::move(session);
  commits_->Submit(
      [this, id, space_name, stored](store::Database&) {
        return write_journal_->CreateSession(id, space_name, stored);
      },
      [this, id, poisoned, done = std::move(done)](Result<void> written) {
        if (!written.ok()) *poisoned = true;
        completions_.Add([this, id, poisoned, done, written] {
          if (!written.ok()) {
            if (LiveSession* created = Find(id); created && created->poisoned == poisoned)
              sessions_.erase(id);
          }
          done(written);
        });
      });
}

bool SessionHost::Publish(LiveSession& s, std::int64_t through) {
  const std::int64_t from = s.durable_seq;
  if (through <= from) return false;
  s.durable_seq = through;
  bool started = false;
  for (std::int64_t seq = from + 1; seq <= through; ++seq) {
    const SessionEvent& e = s.events[static_cast<std::size_t>(seq - 1)];
    started = started || e.name == "generation.started";
    s.subscribers.ForEvent(e.evaluator, [&](ClientLink& link) { Deliver(link, s.id, e); });
  }
  return started;
}

std::optional<session::Refusal> SessionHost::Execute(LiveSession& s, session::Command command,
                                                     Done done) {
  auto outcome = session::Apply(*s.engine, command);
  if (auto* refusal = std::get_if<session::Refusal>(&outcome)) return std::move(*refusal);
  auto events = std::get<std::vector<SessionEvent>>(std::move(outcome));
  const std::string id = s.id;
  auto poisoned = s.poisoned;
  if (events.empty()) {
    // Nothing changed (a score sent again): durable once everything before it is, so the
    // original is.
    commits_->Submit({}, [this, done = std::move(done)](Result<void>) {
      completions_.Add([done] { done(Durable{}); });
    });
    return std::nullopt;
  }
  const bool scored = std::holds_alternative<session::ScoreCommand>(command);
  // A revocation is journaled with the invitation's own record, in one write: both or neither.
  std::string revoked_invite;
  if (const auto* revoke = std::get_if<session::RevokeCommand>(&command))
    revoked_invite = revoke->evaluator;
  // A finished session leaves its best postures (or routine) in the space, stored with its
  // last command.
  std::vector<space::Posture> postures;
  std::vector<space::Routine> routines;
  if (std::any_of(events.begin(), events.end(),
                  [](const SessionEvent& e) { return e.name == "session.finished"; })) {
    if (s.engine->routine_rounds())
      routines = BestRoutines(s);
    else
      postures = BestPostures(s);
  }
  AddImageUrls(s.id, MediaOf(s.engine->config()), &events);
  for (SessionEvent& e : events) s.events.push_back(std::move(e));
  session::JournalEntry entry{
      ++s.ordinal, std::move(command), s.engine->last_seq(), s.engine->Digest(), {}};
  const std::int64_t through = entry.last_seq;
  commits_->Submit(
      [this, id, entry = std::move(entry), poisoned, postures, routines, revoked_invite,
       space_name = s.space_name](store::Database&) -> Result<void> {
        if (*poisoned) return Error{"session " + id, "an earlier change failed to be stored"};
        if (!revoked_invite.empty()) {
          ODORI_ASSIGN_OR_RETURN(revoked, write_journal_->RevokeInvitation(id, revoked_invite));
          if (!revoked) return Error{"invite " + revoked_invite, "was revoked already"};
        }
        auto written = write_journal_->Append(id, entry);
        if (written.ok() && !postures.empty()) {
          auto added = write_spaces_->AddPostures(space_name, postures);
          if (!added.ok()) written = added.error();
        }
        if (written.ok() && !routines.empty()) {
          auto added = write_spaces_->AddRoutines(space_name, routines);
          if (!added.ok()) written = added.error();
        }
        return written;
      },
      [this, id, through, done = std::move(done), poisoned, postures, routines,
       scored](Result<void> written) mutable {
        if (!written.ok()) *poisoned = true;
        // Runs once: what it holds moves on to the service thread.
        completions_.Add([this, id = std::move(id), through, done = std::move(done),
                          poisoned = std::move(poisoned), postures = std::move(postures),
                          routines = std::move(routines), scored, written = std::move(written)] {
          LiveSession* live = Find(id);
          if (!written.ok()) {
            if (live && live->poisoned == poisoned) RebuildAfterFailure(id);
            return done(written.error());
          }
          Durable durable;
          if (live && live->poisoned == poisoned) {
            for (const space::Posture& p : postures) live->space->space->AddPosture(p);
            for (const space::Routine& routine : routines) live->space->space->AddRoutine(routine);
            durable.session = live;
            durable.generation_started = Publish(*live, through);
          }
          if (scored) metrics_.ScoreAccepted();
          done(durable);
        });
      });
  return std::nullopt;
}

void SessionHost::RebuildAfterFailure(const std::string& id) {
  LiveSession* live = Find(id);
  auto stored = read_journal_->LoadSession(id);
  std::unique_ptr<LiveSession> rebuilt;
  if (stored.ok() && *stored) {
    auto again = Rebuild(**stored);
    if (again.ok()) rebuilt = std::move(*again);
  }
  if (!rebuilt) {
    sessions_.erase(id);
    return;
  }
  rebuilt->subscribers = std::move(live->subscribers);
  sessions_[id] = std::move(rebuilt);
}

void SessionHost::StoreInvitation(session::Invitation invitation,
                                  std::function<void(Result<void>)> done) {
  commits_->Submit(
      [this, invitation](store::Database&) { return write_journal_->CreateInvitation(invitation); },
      [this, done = std::move(done)](Result<void> written) {
        completions_.Add([done, written] { done(written); });
      });
}

void SessionHost::StoreRevocation(std::string session, std::string invite,
                                  std::function<void(Result<void>)> done) {
  commits_->Submit(
      [this, session = std::move(session),
       invite = std::move(invite)](store::Database&) -> Result<void> {
        ODORI_ASSIGN_OR_RETURN(revoked, write_journal_->RevokeInvitation(session, invite));
        if (!revoked) return Error{"invite " + invite, "was revoked already"};
        return {};
      },
      [this, done = std::move(done)](Result<void> written) {
        completions_.Add([done, written] { done(written); });
      });
}

std::vector<space::Posture> SessionHost::BestPostures(LiveSession& s) {
  std::vector<space::Posture> out;
  if (s.engine->history().empty()) return out;
  const auto& last = s.engine->history().back();
  for (std::size_t i = 0; i < std::min<std::size_t>(3, last.size()); ++i) {
    space::Posture p;
    p.id = s.space->space->NextId();
    p.name = s.id + " " + last[i].candidate;
    p.elements = last[i].genome;
    p.aesthetic = last[i].fitness;
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<space::Routine> SessionHost::BestRoutines(LiveSession& s) {
  std::vector<space::Routine> out;
  if (s.engine->history().empty() || s.engine->history().back().empty()) return out;
  const session::CandidateResult& best = s.engine->history().back().front();
  space::Routine r = session::DancedRoutine(best.genome, s.engine->config().routines.step,
                                            s.id + " " + best.candidate);
  r.id = s.space->space->NextId();
  out.push_back(std::move(r));
  return out;
}

Result<std::string> SessionHost::EnsureDemoSession() {
  if (sessions_.empty()) {
    ODORI_ASSIGN_OR_RETURN(names, spaces_.Names());
    if (names.empty()) return Error{"demo", "the database holds no space to run a session on"};
    ODORI_ASSIGN_OR_RETURN(loaded, spaces_.Named(names.front()));
    const space::DanceSpace& ds = *loaded->space;
    session::SessionConfig config;
    for (std::size_t l = 0; l < ds.limbs().size(); ++l)
      if (ds.limbs()[l].constraint == space::Constraint::kFree &&
          ds.elements(static_cast<int>(l)).size() > 1)
        config.limbs.push_back(static_cast<int>(l));
    config.population = 8;
    config.generations = 3;
    config.seed = 1;
    config.practice = 2;
    config.balance_check = true;
    for (const space::Posture& p : ds.postures())
      if (p.demonstration != 0 && !config.base) config.base = p.id;
    config.below_id = ds.next_id();
    const std::string id = NewSessionId();
    ODORI_ASSIGN_OR_RETURN(screen, spaces_.ScreenFor(*loaded, config));
    ODORI_ASSIGN_OR_RETURN(engine,
                           session::SessionEngine::Create(id, ds, config, std::move(screen)));
    auto started = session::Apply(engine, session::StartCommand{});
    if (!std::holds_alternative<std::vector<SessionEvent>>(started))
      return Error{"demo", "the demo session does not start"};
    session::StoredSession stored{id, ds.name(), engine.config(), {}, {}};
    stored.commands.push_back({1, session::StartCommand{}, engine.last_seq(), engine.Digest(), {}});
    ODORI_TRY(store::InTransaction(*read_db_, [&]() -> Result<void> {
      auto created = read_journal_->CreateSession(id, ds.name(), engine.config());
      if (created.ok()) created = read_journal_->Append(id, stored.commands.front());
      return created;
    }));
    ODORI_ASSIGN_OR_RETURN(live, Rebuild(stored));
    sessions_[id] = std::move(live);
  }
  return sessions_.begin()->first;
}

}  // namespace odori::service
