#include "server/service/choreography_service.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <nlohmann/json.hpp>

#include "common/json_writer.h"
#include "protocol/codec.h"
#include "renders/render_service.h"
#include "server/evolve/network_scorer.h"
#include "server/service/candidate_images.h"
#include "server/service/event_fanout.h"
#include "server/service/routine_showcase.h"
#include "server/service/tokens.h"
#include "server/space/robot_pose.h"
#include "server/session/session_command.h"
#include "server/session/session_export.h"
#include "server/session/session_replay.h"
#include "server/space/sqlite_store.h"

namespace odori::service {
namespace {

using nlohmann::json;
using protocol::ErrorCode;
using session::Command;
using session::SessionEvent;

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string_view RoleName(Role role) {
  switch (role) {
    case Role::kOperator:
      return "operator";
    case Role::kEvaluator:
      return "evaluator";
    case Role::kNone:
      break;
  }
  return "none";
}

// The protocol field an engine error is about.
std::string FieldOf(const Error& e) {
  if (e.where == "base posture") return "base";
  if (e.where == "evolving limbs" || e.where.rfind("limb ", 0) == 0) return "limbs";
  if (e.where.rfind("criteria", 0) == 0) return "criteria";
  if (e.where == "population" || e.where == "generations" || e.where == "elite")
    return e.where == "elite" ? "population" : e.where;
  return {};
}

}  // namespace

// A session being served: its engine, every event it has emitted (seq i at index i - 1), how
// far they are durable, and who listens.
struct ChoreographyService::LiveSession {
  std::string id;
  std::string space_name;
  LoadedSpace* space = nullptr;
  std::unique_ptr<session::SessionEngine> engine;
  std::vector<SessionEvent> events;
  std::int64_t durable_seq = 0;
  std::int64_t ordinal = 0;
  Subscribers subscribers;
  // A checked routine session's routines sent to be danced, and what came back for the
  // routines still unchecked (journaled together once all of them are in).
  std::set<std::string> checking;
  std::map<std::string, session::RoutineCheck> checked;
  // The generation whose scores the machine evaluator is being taught on the learning thread.
  int teaching = -1;
  // Set by the writer when one of this session's writes failed: later ones must not land after
  // the gap. The session is then rebuilt from what is durable.
  std::shared_ptr<std::atomic<bool>> poisoned = std::make_shared<std::atomic<bool>>(false);
};

// One request being answered: exactly one reply, however many paths lead to it.
class ChoreographyService::Request {
 public:
  Request(ChoreographyService* service, const std::shared_ptr<ClientLink>& link, std::string id,
          std::string type, double arrived)
      : service_(service),
        link_(link),
        id_(std::move(id)),
        type_(std::move(type)),
        arrived_(arrived) {}

  [[nodiscard]] Principal who() const {
    auto link = link_.lock();
    return link ? link->principal : Principal{};
  }
  [[nodiscard]] std::shared_ptr<ClientLink> link() const { return link_.lock(); }
  [[nodiscard]] const std::string& id() const { return id_; }

  void Ok(const json& result) { OkText(result.dump()); }
  /// A result already written as a JSON object.
  void OkText(std::string result_json) {
    Send(protocol::Serialize(protocol::Result{id_, std::move(result_json)}));
  }
  void Raw(std::string frame) { Send(std::move(frame)); }
  void Fail(ErrorCode code, std::string message, std::string field = {}) {
    service_->metrics_.ErrorReply(std::string(protocol::ErrorCodeName(code)));
    Send(
        protocol::Serialize(protocol::ErrorReply{id_, code, std::move(message), std::move(field)}));
  }
  void Refused(const session::Refusal& r) { Fail(r.code, r.message, r.field); }

 private:
  void Send(std::string frame) {
    if (replied_) return;
    replied_ = true;
    service_->metrics_.RequestLatency(type_, Now() - arrived_);
    if (auto link = link_.lock()) link->Send(std::move(frame));
  }

  ChoreographyService* service_;
  std::weak_ptr<ClientLink> link_;
  std::string id_, type_;
  double arrived_;
  bool replied_ = false;
};

ChoreographyService::ChoreographyService(Options options, Post post, std::string operator_hash)
    : options_(std::move(options)),
      completions_(std::move(post)),
      invitations_(std::move(operator_hash)) {}

ChoreographyService::~ChoreographyService() {
  learner_.reset();   // a lesson under way finishes; its result is not journaled
  exporter_.reset();  // an export under way finishes; its reply goes nowhere
  commits_.reset();  // everything submitted is written first
  showcase_.reset();  // it draws through the renderers
  renders_.reset();
}

Result<std::unique_ptr<ChoreographyService>> ChoreographyService::Start(Options options,
                                                                        Post post) {
  if (options.operator_token.size() < 16)
    return Error{"operator token", "must be at least 16 characters (128 bits when random)"};
  std::string hash = HashToken(options.operator_token);
  std::unique_ptr<ChoreographyService> s(
      new ChoreographyService(std::move(options), post, std::move(hash)));
  ODORI_ASSIGN_OR_RETURN(read_db, store::Database::Open(s->options_.db));
  s->read_db_ = read_db;
  ODORI_ASSIGN_OR_RETURN(read_spaces, space::OpenSqliteStore(read_db));
  s->spaces_ = std::make_unique<LoadedSpaces>(std::move(read_spaces));
  s->read_journal_ = std::make_unique<session::SessionJournal>(read_db);
  ODORI_ASSIGN_OR_RETURN(write_db, store::Database::Open(s->options_.db));
  ODORI_ASSIGN_OR_RETURN(write_spaces, space::OpenSqliteStore(write_db));
  s->write_spaces_ = std::move(write_spaces);
  s->write_journal_ = std::make_unique<session::SessionJournal>(write_db);
  s->commits_ = std::make_unique<store::CommitQueue>(write_db);
  s->learner_ = std::make_unique<TaskThread>();
  ODORI_ASSIGN_OR_RETURN(export_db, store::Database::Open(s->options_.db));
  s->export_journal_ = std::make_unique<session::SessionJournal>(export_db);
  s->exporter_ = std::make_unique<TaskThread>();
  ODORI_TRY(s->Recover());
  if (s->options_.render_workers > 0) {
    auto renders = renders::RenderService::Start({s->options_.render_workers, 128u << 20});
    if (!renders.ok()) return renders.error();
    s->renders_ = std::move(*renders);
  }
  s->showcase_ = std::make_unique<RoutineShowcase>(s->renders_.get(), 360, 360, 12.0);
  for (auto& [id, live] : s->sessions_) s->StartServerWork(*live);
  return s;
}

Result<std::unique_ptr<ChoreographyService::LiveSession>> ChoreographyService::Rebuild(
    const session::StoredSession& stored) {
  const std::string where = "session " + stored.id;
  auto space = spaces_->Named(stored.space);
  if (!space.ok()) return Fail(where, space.error().message);
  ODORI_ASSIGN_OR_RETURN(screen, spaces_->ScreenFor(**space, stored.config));
  ODORI_ASSIGN_OR_RETURN(
      scorer, evolve::ScorerForSession(*(*space)->space, (*space)->robot->model, stored.config));
  ODORI_ASSIGN_OR_RETURN(replayed, session::Replay(stored, *(*space)->space, std::move(screen),
                                                   std::move(scorer)));
  auto s = std::make_unique<LiveSession>();
  s->id = stored.id;
  s->space_name = stored.space;
  s->space = *space;
  s->engine = std::make_unique<session::SessionEngine>(std::move(replayed.engine));
  s->events = std::move(replayed.events);
  AddImageUrls(s->id, s->engine->routine_rounds() != nullptr, &s->events);
  s->ordinal = static_cast<std::int64_t>(stored.commands.size());
  s->durable_seq = s->engine->last_seq();
  return s;
}

Result<void> ChoreographyService::Recover() {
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
  ODORI_ASSIGN_OR_RETURN(invitations, read_journal_->Invitations());
  invitations_.Load(std::move(invitations));
  return {};
}

ChoreographyService::LiveSession* ChoreographyService::Find(const std::string& id) {
  auto it = sessions_.find(id);
  return it == sessions_.end() ? nullptr : it->second.get();
}

void ChoreographyService::Publish(LiveSession& s, std::int64_t through) {
  const std::int64_t from = s.durable_seq;
  if (through <= from) return;
  s.durable_seq = through;
  bool started = false;
  for (std::int64_t seq = from + 1; seq <= through; ++seq) {
    const SessionEvent& e = s.events[static_cast<std::size_t>(seq - 1)];
    started = started || e.name == "generation.started";
    s.subscribers.ForEvent(e.evaluator, [&](ClientLink& link) { Deliver(link, s.id, e); });
  }
  if (started) Prerender(s);
  StartServerWork(s);
}

void ChoreographyService::StartServerWork(LiveSession& s) {
  CheckRoutines(s);
  TeachMachine(s);
}

void ChoreographyService::TeachMachine(LiveSession& s) {
  if (!s.engine->learning() || s.teaching == s.engine->generation()) return;
  s.teaching = s.engine->generation();
  // The samples' features are taken here (they read the space); only training leaves.
  std::shared_ptr<session::MachineScorer::Lesson> lesson = s.engine->LessonToLearn();
  learner_->Post([this, id = s.id, generation = s.teaching, lesson, same = s.poisoned] {
    const double started = Now();
    lesson->Run();
    metrics_.MachineLearned(Now() - started);
    completions_.Add([this, id, generation, lesson, same] { MachineTaught(id, generation, lesson, same); });
  });
}

void ChoreographyService::MachineTaught(const std::string& id, int generation,
                                        std::shared_ptr<session::MachineScorer::Lesson> lesson,
                                        const std::shared_ptr<std::atomic<bool>>& taught) {
  LiveSession* s = Find(id);
  // A session rebuilt meanwhile (after a failed write) has a machine of its own, taught anew.
  if (!s || s->poisoned != taught || s->teaching != generation || !s->engine->learning() ||
      s->engine->generation() != generation)
    return;
  s->teaching = -1;
  auto r = std::make_shared<Request>(this, nullptr, "", "machine.learn", Now());
  Execute(std::move(r), *s, session::MachineLearnedCommand{generation, std::move(lesson)},
          [](Request&) {});
}

void ChoreographyService::CheckRoutines(LiveSession& s) {
  if (!s.engine->routine_rounds() || !s.engine->config().routines.check) return;
  const session::Phase phase = s.engine->phase();
  if (phase == session::Phase::kClosed || phase == session::Phase::kFinished) return;
  const int generation = s.engine->generation();
  for (const auto& [cid, routine] : s.engine->Unchecked()) {
    if (!s.checking.insert(cid).second) continue;
    auto job = CandidateJob(s, cid, routine);
    if (!job.ok()) {
      RoutineDanced(s.id, generation, {cid, true, 0.0, job.error().ToString()});
      continue;
    }
    showcase_->Submit(std::move(*job), [this, id = s.id, generation,
                                       cid](const Result<RoutineShowing>& shown) {
      if (!shown.ok() && shown.error().message == RoutineShowcase::kStopping) return;
      session::RoutineCheck check{cid, true, 0.0, {}};
      if (shown.ok()) {
        check.fell = shown->fell;
        check.at = shown->fell ? shown->fall_time : 0.0;
        check.reason = shown->fall_reason;
      } else {
        check.reason = shown.error().ToString();  // a routine that cannot be danced is not shown
      }
      completions_.Add([this, id, generation, check] { RoutineDanced(id, generation, check); });
    });
  }
}

void ChoreographyService::RoutineDanced(const std::string& id, int generation,
                                        session::RoutineCheck check) {
  LiveSession* s = Find(id);
  if (!s || s->engine->generation() != generation) return;
  const session::Phase phase = s->engine->phase();
  if (phase == session::Phase::kClosed || phase == session::Phase::kFinished) return;
  s->checked[check.candidate] = std::move(check);
  session::RoutinesCheckedCommand command{generation, {}};
  for (const auto& [cid, routine] : s->engine->Unchecked()) {
    auto it = s->checked.find(cid);
    if (it == s->checked.end()) return;  // more to come
    command.checks.push_back(it->second);
  }
  s->checked.clear();
  // The server's own command, journaled like the others; nobody waits for its reply.
  auto r = std::make_shared<Request>(this, nullptr, "", "routines.check", Now());
  Execute(std::move(r), *s, std::move(command), [](Request&) {});
}

void ChoreographyService::Execute(std::shared_ptr<Request> r, LiveSession& s, Command command,
                                  std::function<void(Request&)> then) {
  auto outcome = session::Apply(*s.engine, command);
  if (auto* refusal = std::get_if<session::Refusal>(&outcome)) {
    r->Refused(*refusal);
    return;
  }
  auto events = std::get<std::vector<SessionEvent>>(std::move(outcome));
  const std::string id = s.id;
  auto poisoned = s.poisoned;
  if (events.empty()) {
    // Nothing changed (a score sent again): answer once everything before it is durable, so
    // the original is.
    commits_->Submit({}, [this, r, then](Result<void>) { completions_.Add([r, then] { then(*r); }); });
    return;
  }
  const bool scored = std::holds_alternative<session::ScoreCommand>(command);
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
  AddImageUrls(s.id, s.engine->routine_rounds() != nullptr, &events);
  for (SessionEvent& e : events) s.events.push_back(std::move(e));
  session::JournalEntry entry{
      ++s.ordinal, std::move(command), s.engine->last_seq(), s.engine->Digest(), {}};
  const std::int64_t through = entry.last_seq;
  commits_->Submit(
      [this, id, entry = std::move(entry), poisoned, postures, routines,
       space_name = s.space_name](store::Database&) -> Result<void> {
        if (*poisoned) return Error{"session " + id, "an earlier change failed to be stored"};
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
      [this, id, through, r = std::move(r), then = std::move(then), poisoned, postures, routines,
       scored](Result<void> written) mutable {
        if (!written.ok()) *poisoned = true;
        // Runs once: what it holds moves on to the service thread.
        completions_.Add([this, id = std::move(id), through, r = std::move(r), then = std::move(then),
                  poisoned = std::move(poisoned), postures = std::move(postures),
                  routines = std::move(routines), scored, written = std::move(written)] {
          LiveSession* live = Find(id);
          if (!written.ok()) {
            r->Fail(ErrorCode::kInternal, "the change could not be stored (" +
                                              written.error().message + "); nothing was changed");
            if (live && live->poisoned == poisoned) {
              // Serve what is durable: rebuild the session from its journal.
              auto stored = read_journal_->LoadSession(id);
              std::unique_ptr<LiveSession> rebuilt;
              if (stored.ok() && *stored) {
                auto again = Rebuild(**stored);
                if (again.ok()) rebuilt = std::move(*again);
              }
              if (rebuilt) {
                rebuilt->subscribers = std::move(live->subscribers);
                LiveSession& again = *rebuilt;
                sessions_[id] = std::move(rebuilt);
                StartServerWork(again);
              } else {
                sessions_.erase(id);
              }
            }
            return;
          }
          if (live && live->poisoned == poisoned) {
            for (const space::Posture& p : postures) live->space->space->AddPosture(p);
            for (const space::Routine& routine : routines) live->space->space->AddRoutine(routine);
            Publish(*live, through);
          }
          if (scored) metrics_.ScoreAccepted();
          then(*r);
        });
      });
}

void ChoreographyService::Prerender(LiveSession& s) {
  if (!renders_) return;
  if (s.engine->routine_rounds()) {
    for (const auto& [cid, routine] : s.engine->candidates())
      RenderRoutineCandidate(s, cid, routine, true, [](HttpReply) {});
    return;
  }
  const renders::View view =
      renders::ParseView(options_.image_view).value_or(renders::View::kThreeQuarter);
  for (const auto& [cid, genome] : s.engine->candidates())
    RenderCandidate(s, genome, view, true, Now(), [](HttpReply) {});
}

void ChoreographyService::GetRender(std::string_view token, std::string_view id,
                                    std::string_view format, std::string_view view_name,
                                    std::function<void(HttpReply)> done) {
  const double started = Now();
  auto who = invitations_.Authenticate(token);
  if (!who.ok()) return done({401, "text/plain; charset=utf-8", "token: " + who.error().message});
  const std::size_t dot = id.find('.');
  if (dot == std::string_view::npos)
    return done({404, "text/plain; charset=utf-8", "no such render: " + std::string(id)});
  const std::string sid(id.substr(0, dot)), cid(id.substr(dot + 1));
  if (who->role == Role::kEvaluator && who->session != sid)
    return done({403, "text/plain; charset=utf-8",
                 "this invitation is for session " + who->session + ", not " + sid});
  LiveSession* s = Find(sid);
  if (!s) return done({404, "text/plain; charset=utf-8", "no session " + sid});
  const bool routines = s->engine->routine_rounds() != nullptr;
  if (routines ? format != "webp" && format != "json" : format != "png")
    return done({404, "text/plain; charset=utf-8",
                 "session " + sid + "'s candidates are " +
                     (routines ? "routines, shown as <candidate>.webp (and <candidate>.json, "
                                 "how the robot danced it)"
                               : "postures, shown as <candidate>.png")});
  if (routines) {
    if (format == "json" && who->role != Role::kOperator)
      return done({403, "text/plain; charset=utf-8", "playback reports are for operators"});
    const session::Genome* routine = s->engine->GenomeOf(cid);
    if (!routine || (who->role == Role::kEvaluator && s->engine->Withheld(cid)))
      return done({404, "text/plain; charset=utf-8", "session " + sid + " has no candidate " + cid});
    return RenderRoutineCandidate(*s, cid, *routine, format == "webp", std::move(done));
  }
  auto view = renders::ParseView(view_name.empty() ? options_.image_view : view_name);
  if (!view)
    return done({400, "text/plain; charset=utf-8",
                 "view: must be front, side, three-quarter or top, not " + std::string(view_name)});
  const session::Genome* genome = nullptr;
  bool practice = false;
  if (cid.rfind("practice-", 0) == 0) {
    const std::vector<const space::Posture*> items =
        PracticePostures(*s->space->space, s->engine->config());
    const std::string k = cid.substr(9);
    const std::size_t n = k.size() < 3 && !k.empty() && std::all_of(k.begin(), k.end(), ::isdigit)
                              ? std::stoul(k)
                              : 0;
    if (n >= 1 && n <= items.size()) genome = &items[n - 1]->elements;
    practice = true;
  }
  if (!genome) genome = s->engine->GenomeOf(cid);
  if (!genome)
    return done({404, "text/plain; charset=utf-8", "session " + sid + " has no candidate " + cid});
  if (!renders_) return done({503, "text/plain; charset=utf-8", "rendering is off on this server"});
  RenderCandidate(*s, *genome, *view, !practice, started, std::move(done));
}

void ChoreographyService::GetRoutine(std::string_view token, std::string_view space_name,
                                     std::string_view routine_name, std::string_view file,
                                     std::function<void(HttpReply)> done) {
  auto who = invitations_.Authenticate(token);
  if (!who.ok()) return done({401, "text/plain; charset=utf-8", "token: " + who.error().message});
  if (who->role != Role::kOperator)
    return done({403, "text/plain; charset=utf-8", "routine playback is for operators"});
  if (file != "webp" && file != "json")
    return done({404, "text/plain; charset=utf-8",
                 "a routine is shown as <name>.webp (video) or <name>.json (balance report)"});
  auto loaded = spaces_->Named(std::string(space_name));
  if (!loaded.ok()) return done({404, "text/plain; charset=utf-8", loaded.error().message});
  const space::DanceSpace& ds = *(*loaded)->space;
  const space::Routine* routine = ds.FindRoutine(std::string(routine_name));
  if (!routine)
    return done({404, "text/plain; charset=utf-8",
                 "space " + ds.name() + " has no routine " + std::string(routine_name)});
  if (!showcase_) return done({503, "text/plain; charset=utf-8", "rendering is off on this server"});
  const robot::RobotModel& model = (*loaded)->robot->model;
  auto keyposes = space::RoutineKeyposes(ds, model, *routine);
  if (!keyposes.ok()) return done({422, "text/plain; charset=utf-8", keyposes.error().ToString()});
  RoutineShowcase::Job job;
  job.key = ds.name() + "/" + routine->name + "/" + std::to_string(routine->id);
  job.title = routine->name;
  job.space = ds.name();
  job.model = &model;
  job.keyposes = std::move(*keyposes);
  Show(std::move(job), file == "webp", std::move(done));
}

void ChoreographyService::Show(RoutineShowcase::Job job, bool video,
                               std::function<void(HttpReply)> done) {
  showcase_->Submit(std::move(job), [this, done, video](const Result<RoutineShowing>& shown) {
    HttpReply reply;
    if (!shown.ok())
      reply = {500, "text/plain; charset=utf-8", shown.error().ToString()};
    else if (video && shown->webp.empty())
      reply = {503, "text/plain; charset=utf-8", "rendering is off on this server"};
    else if (video)
      reply = {200, "image/webp", shown->webp};
    else
      reply = {200, "application/json", shown->report_json};
    completions_.Add([done, reply = std::move(reply)] { done(reply); });
  });
}

void ChoreographyService::GetExport(std::string_view token, std::string_view session,
                                    std::string_view file, std::function<void(HttpReply)> done) {
  constexpr const char* kText = "text/plain; charset=utf-8";
  auto who = invitations_.Authenticate(token);
  if (!who.ok()) return done({401, kText, "token: " + who.error().message});
  if (who->role != Role::kOperator) return done({403, kText, "exports are for operators"});
  const std::string sid(session);
  const auto found = sessions_.find(sid);
  if (found == sessions_.end()) return done({404, kText, "no session " + sid});
  const session::SessionEngine& engine = *found->second->engine;
  if (file == "scores.csv") {
    // Everything acknowledged is committed, so the exporter's own connection sees it all.
    exporter_->Post([this, sid, criteria = engine.criteria(), done = std::move(done)] {
      HttpReply reply;
      auto scores = export_journal_->Scores(sid);
      auto invitations = export_journal_->Invitations();
      if (!scores.ok())
        reply = {500, kText, scores.error().message};
      else if (!invitations.ok())
        reply = {500, kText, invitations.error().message};
      else
        reply = {200, "text/csv; charset=utf-8",
                 session::ScoresCsv(criteria, *scores, *invitations)};
      completions_.Add([done, reply = std::move(reply)] { done(reply); });
    });
    return;
  }
  if (file == "report.json") {
    auto stored = read_journal_->LoadSession(sid);
    if (!stored.ok()) return done({500, kText, stored.error().message});
    if (!*stored) return done({404, kText, "session " + sid + " is not stored"});
    return done({200, "application/json", session::ReportJson(**stored, engine)});
  }
  done({404, kText, "no export " + std::string(file) + " (there are scores.csv and report.json)"});
}

void ChoreographyService::RenderCandidate(const LiveSession& s, const session::Genome& genome,
                                          renders::View view, bool highlight, double started,
                                          std::function<void(HttpReply)> done) {
  const space::DanceSpace& ds = *s.space->space;
  space::Posture posture;
  posture.elements = genome;
  auto q = space::ToConfiguration(ds, s.space->robot->model, ds.PostureRobotValues(posture));
  if (!q.ok()) return done({500, "text/plain; charset=utf-8", q.error().message});
  renders::RenderJob job;
  job.robot_key = s.space_name;
  job.model = &s.space->robot->model;
  job.q = std::move(*q);
  job.view.view = view;
  job.view.settings.width = options_.image_width;
  job.view.settings.height = options_.image_height;
  // Tint what evolution changed: the evolving limbs whose element differs from the base.
  const space::Posture* base = ds.FindPosture(s.engine->config().base);
  for (int l : s.engine->config().limbs)
    if (highlight && base && base->elements[static_cast<std::size_t>(l)] != genome[static_cast<std::size_t>(l)])
      for (int j : ds.limbs()[static_cast<std::size_t>(l)].joints)
        job.view.scene.highlight_joints.insert(ds.joints()[static_cast<std::size_t>(j)].name);
  renders_->Submit(std::move(job), [this, done, started](Result<renders::RenderedImage> image) {
    completions_.Add([this, done, started, image = std::move(image)] {
      metrics_.RenderLatency(Now() - started);
      if (!image.ok()) return done({500, "text/plain; charset=utf-8", image.error().message});
      done({200, "image/png", std::string(image->bytes->begin(), image->bytes->end())});
    });
  });
}

Result<RoutineShowcase::Job> ChoreographyService::CandidateJob(const LiveSession& s,
                                                               const std::string& candidate,
                                                               const session::Genome& routine) {
  const space::DanceSpace& ds = *s.space->space;
  const space::Routine r =
      session::DancedRoutine(routine, s.engine->config().routines.step, s.id + " " + candidate);
  ODORI_ASSIGN_OR_RETURN(keyposes, space::RoutineKeyposes(ds, s.space->robot->model, r));
  RoutineShowcase::Job job;
  job.key = "session/" + s.id + "/" + candidate;
  job.title = r.name;
  job.space = ds.name();
  job.model = &s.space->robot->model;
  job.keyposes = std::move(keyposes);
  return job;
}

void ChoreographyService::RenderRoutineCandidate(const LiveSession& s,
                                                 const std::string& candidate,
                                                 const session::Genome& routine, bool video,
                                                 std::function<void(HttpReply)> done) {
  auto job = CandidateJob(s, candidate, routine);
  if (!job.ok()) return done({500, "text/plain; charset=utf-8", job.error().ToString()});
  Show(std::move(*job), video, [this, done, started = Now()](HttpReply reply) {
    metrics_.RenderLatency(Now() - started);
    done(std::move(reply));
  });
}

HttpReply ChoreographyService::Health() const {
  return {200, "application/json",
          json{{"status", "ok"},
               {"server", options_.server_name},
               {"sessions", sessions_.size()},
               {"connections", metrics_.open_connections()}}
              .dump()};
}

HttpReply ChoreographyService::MetricsPage() const {
  Metrics::Gauges g;
  g.sessions = sessions_.size();
  if (renders_) {
    const renders::RenderMetrics m = renders_->metrics();
    g.render_queue = m.queue_length;
    g.render_in_flight = m.in_flight;
    g.rendered = m.rendered;
    g.render_cache_hits = m.cache_hits;
    g.render_worker_processes = m.worker_processes;
  }
  const RoutineShowcase::Stats shown = showcase_->stats();
  g.routines_danced = shown.danced;
  g.routine_cache_bytes = shown.kept_bytes;
  const store::CommitQueue::Stats c = commits_->stats();
  g.commit_waiting = c.waiting;
  g.commits = c.transactions;
  g.committed_writes = c.writes;
  g.commit_seconds = c.commit_seconds;
  g.writer_checkpoint_seconds = c.writer_checkpoint_seconds;
  return {200, "text/plain; version=0.0.4; charset=utf-8", metrics_.Text(g)};
}

void ChoreographyService::Flush() { commits_->Flush(); }

// --- connections -------------------------------------------------------------------------------

void ChoreographyService::OnOpen(const std::shared_ptr<ClientLink>& link) {
  link->allowance = options_.limits.max_messages_per_second;
  link->last_message = std::chrono::steady_clock::now();
  metrics_.ConnectionOpened();
}

void ChoreographyService::OnClose(const std::shared_ptr<ClientLink>& link) {
  metrics_.ConnectionClosed();
  for (const std::string& sid : link->sessions)
    if (LiveSession* s = Find(sid)) s->subscribers.Remove(link.get());
}

void ChoreographyService::OnBinaryFrame(const std::shared_ptr<ClientLink>& link) {
  metrics_.ErrorReply("bad_request");
  link->Send(protocol::Serialize(
      protocol::ErrorReply{"", ErrorCode::kBadRequest,
                           "binary frames are not part of the protocol; send JSON text", ""}));
}

void ChoreographyService::OnOversizeFrame(const std::shared_ptr<ClientLink>& link) {
  metrics_.ErrorReply("too_large");
  link->Send(protocol::Serialize(protocol::ErrorReply{
      "", ErrorCode::kTooLarge,
      "frame is larger than " + std::to_string(options_.limits.max_frame_bytes) + " bytes", ""}));
  link->Close(1009, "frame too large");
}

void ChoreographyService::OnFrame(const std::shared_ptr<ClientLink>& link, std::string_view frame) {
  if (link->closing) return;
  const double arrived = Now();
  // Token bucket: max_messages_per_second, with a burst of one second's worth.
  const auto now = std::chrono::steady_clock::now();
  const double rate = options_.limits.max_messages_per_second;
  link->allowance =
      std::min(rate, link->allowance +
                         rate * std::chrono::duration<double>(now - link->last_message).count());
  link->last_message = now;
  auto parsed = protocol::ParseClientMessage(frame, options_.limits);
  if (link->allowance < 1.0) {
    const std::string id = std::holds_alternative<protocol::ClientMessage>(parsed)
                               ? protocol::RequestId(std::get<protocol::ClientMessage>(parsed))
                               : std::get<protocol::Rejection>(parsed).id;
    Request r(this, link, id, "rate_limited", arrived);
    r.Fail(ErrorCode::kRateLimited, "more than " +
                                        std::to_string(options_.limits.max_messages_per_second) +
                                        " messages per second; this one was not carried out");
    return;
  }
  link->allowance -= 1.0;
  if (auto* rejection = std::get_if<protocol::Rejection>(&parsed)) {
    metrics_.Message("invalid");
    metrics_.ErrorReply(std::string(protocol::ErrorCodeName(rejection->code)));
    link->Send(protocol::Serialize(protocol::ToErrorReply(*rejection)));
    if (rejection->code == ErrorCode::kVersionUnsupported) {
      link->closing = true;
      link->Close(1002, "protocol version unsupported");
    }
    return;
  }
  const auto& message = std::get<protocol::ClientMessage>(parsed);
  metrics_.Message(std::string(protocol::TypeName(message)));
  Dispatch(link, message, arrived);
}

void ChoreographyService::Dispatch(const std::shared_ptr<ClientLink>& link,
                                   const protocol::ClientMessage& message, double arrived) {
  auto r = std::make_shared<Request>(this, link, protocol::RequestId(message),
                                     std::string(protocol::TypeName(message)), arrived);
  const Role role = link->principal.role;
  if (const auto* hello = std::get_if<protocol::Hello>(&message)) {
    if (role != Role::kNone)
      return r->Fail(ErrorCode::kConflict, "this connection has said hello already");
    return OnHello(r, *hello);
  }
  if (role == Role::kNone) return r->Fail(ErrorCode::kUnauthorized, "say hello with a token first");
  if (role == Role::kEvaluator) {
    // A revoked invitation stops working on connections that are already open too.
    if (invitations_.IsRevoked(link->principal.evaluator)) {
      r->Fail(ErrorCode::kUnauthorized, "this invitation was revoked");
      link->closing = true;
      link->Close(1008, "invitation revoked");
      return;
    }
  }
  const bool operator_only = std::holds_alternative<protocol::SessionCreate>(message) ||
                             std::holds_alternative<protocol::SessionControl>(message) ||
                             std::holds_alternative<protocol::SessionList>(message) ||
                             std::holds_alternative<protocol::SpaceList>(message) ||
                             std::holds_alternative<protocol::InviteCreate>(message) ||
                             std::holds_alternative<protocol::InviteRevoke>(message);
  if (operator_only && role != Role::kOperator)
    return r->Fail(ErrorCode::kForbidden,
                   std::string(protocol::TypeName(message)) + " is for operators");
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, protocol::SessionCreate>) OnSessionCreate(r, m);
        if constexpr (std::is_same_v<T, protocol::SessionControl>) OnSessionControl(r, m);
        if constexpr (std::is_same_v<T, protocol::SessionGet>) OnSessionGet(r, m);
        if constexpr (std::is_same_v<T, protocol::SessionList>) OnSessionList(r);
        if constexpr (std::is_same_v<T, protocol::SpaceList>) OnSpaceList(r);
        if constexpr (std::is_same_v<T, protocol::InviteCreate>) OnInviteCreate(r, m);
        if constexpr (std::is_same_v<T, protocol::InviteRevoke>) OnInviteRevoke(r, m);
        if constexpr (std::is_same_v<T, protocol::ScoreSubmit>) OnScoreSubmit(r, m);
        if constexpr (std::is_same_v<T, protocol::EventsResume>) OnEventsResume(r, m);
      },
      message);
}

// --- requests ----------------------------------------------------------------------------------

void ChoreographyService::OnHello(const std::shared_ptr<Request>& r, const protocol::Hello& m) {
  auto link = r->link();
  if (!link) return;
  auto who = invitations_.Authenticate(m.token);
  if (!who.ok()) {
    r->Fail(ErrorCode::kUnauthorized, "token: " + who.error().message, "token");
    link->closing = true;
    link->Close(1008, "unauthorized");
    return;
  }
  protocol::Welcome welcome;
  welcome.id = m.id;
  welcome.role = std::string(RoleName(who->role));
  welcome.server = options_.server_name;
  welcome.limits = options_.limits;
  if (who->role == Role::kOperator) {
    link->principal = *who;
    return r->Raw(protocol::Serialize(welcome));
  }
  welcome.session = who->session;
  LiveSession* s = Find(who->session);
  if (!s) {
    r->Fail(ErrorCode::kUnauthorized, "the invitation's session " + who->session + " is gone");
    link->closing = true;
    link->Close(1008, "unauthorized");
    return;
  }
  link->principal = *who;
  const session::Phase phase = s->engine->phase();
  if (phase == session::Phase::kClosed || phase == session::Phase::kFinished)
    return r->Raw(protocol::Serialize(welcome));  // it may still look, not join
  // Joining the panel is a journaled command (the evaluator is given candidates from now on).
  Execute(r, *s, session::JoinCommand{who->evaluator},
          [frame = protocol::Serialize(welcome)](Request& req) { req.Raw(frame); });
}

void ChoreographyService::OnSessionCreate(const std::shared_ptr<Request>& r,
                                          const protocol::SessionCreate& m) {
  auto loaded = spaces_->Named(m.space);
  if (!loaded.ok())
    return r->Fail(ErrorCode::kNotFound, "space: " + loaded.error().message, "space");
  const space::DanceSpace& ds = *(*loaded)->space;
  session::SessionConfig config;
  for (std::size_t i = 0; i < m.limbs.size(); ++i) {
    auto it = std::find_if(ds.limbs().begin(), ds.limbs().end(),
                           [&](const space::Limb& l) { return l.name == m.limbs[i]; });
    if (it == ds.limbs().end()) {
      std::string names;
      for (const space::Limb& l : ds.limbs()) names += (names.empty() ? "" : ", ") + l.name;
      return r->Fail(ErrorCode::kBadRequest,
                     "limbs[" + std::to_string(i) + "]: space " + ds.name() + " has no limb '" +
                         m.limbs[i] + "' (it has " + names + ")",
                     "limbs[" + std::to_string(i) + "]");
    }
    config.limbs.push_back(static_cast<int>(it - ds.limbs().begin()));
  }
  config.population = m.population;
  config.generations = m.generations;
  config.seed = m.seed;
  config.criteria = m.criteria;
  config.panel = m.panel;
  config.base = m.base;
  config.practice = m.practice;
  config.balance_check = m.balance_check;
  config.reference = m.reference;
  config.repeats = m.repeats;
  config.machine.enabled = m.machine.enabled;
  config.machine.threshold = m.machine.threshold;
  config.machine.min_share = m.machine.min_share;
  config.machine.pool = m.machine.pool;
  config.machine.ahead = m.machine.ahead;
  config.machine.wait_for_learning = true;  // trained on the learning thread (TeachMachine)
  config.routines.enabled = m.routines.enabled;
  config.routines.length = m.routines.length;
  config.routines.tau = m.routines.tau;
  config.routines.alpha = m.routines.alpha;
  config.routines.gamma = m.routines.gamma;
  config.routines.step = m.routines.step;
  config.routines.smoothness = m.routines.smoothness;
  config.routines.warmup = m.routines.warmup;
  config.routines.check = m.routines.check;
  config.routines.fall_penalty = m.routines.fall_penalty;
  if (!config.base) {
    for (const space::Posture& p : ds.postures())
      if (p.demonstration != 0) {
        config.base = p.id;
        break;
      }
    if (!config.base && !ds.postures().empty()) config.base = ds.postures().front().id;
    if (!config.base)
      return r->Fail(ErrorCode::kBadRequest,
                     "space: " + ds.name() + " has no posture to start from", "space");
  }
  config.below_id = ds.next_id();
  std::string id;
  do id = "s" + std::to_string(next_session_++);
  while (sessions_.count(id));
  auto screen = spaces_->ScreenFor(**loaded, config);
  if (!screen.ok()) return r->Fail(ErrorCode::kInternal, screen.error().ToString());
  auto scorer = evolve::ScorerForSession(ds, (*loaded)->robot->model, config);
  if (!scorer.ok()) return r->Fail(ErrorCode::kInternal, scorer.error().ToString());
  auto engine =
      session::SessionEngine::Create(id, ds, config, std::move(*screen), std::move(*scorer));
  if (!engine.ok()) {
    const std::string field = FieldOf(engine.error());
    return r->Fail(ErrorCode::kBadRequest, engine.error().where + ": " + engine.error().message,
                   field);
  }
  auto live = std::make_unique<LiveSession>();
  live->id = id;
  live->space_name = ds.name();
  live->space = *loaded;
  live->engine = std::make_unique<session::SessionEngine>(std::move(*engine));
  if (auto link = r->link()) {
    link->sessions.insert(id);
    live->subscribers.Add(link);
  }
  LiveSession& s = *live;
  sessions_[id] = std::move(live);
  const std::string space_name = ds.name();
  const session::SessionConfig stored = s.engine->config();
  auto poisoned = s.poisoned;
  commits_->Submit(
      [this, id, space_name, stored](store::Database&) {
        return write_journal_->CreateSession(id, space_name, stored);
      },
      [this, r, id, poisoned](Result<void> written) {
        if (!written.ok()) *poisoned = true;
        completions_.Add([this, r, id, poisoned, written] {
          LiveSession* created = Find(id);
          if (!written.ok()) {
            if (created && created->poisoned == poisoned) sessions_.erase(id);
            return r->Fail(ErrorCode::kInternal,
                           "the session could not be stored (" + written.error().message + ")");
          }
          if (created) r->OkText(SessionJson(*created, r->who()));
        });
      });
}

void ChoreographyService::OnSessionControl(const std::shared_ptr<Request>& r,
                                           const protocol::SessionControl& m) {
  LiveSession* s = Find(m.session);
  if (!s) return r->Fail(ErrorCode::kNotFound, "session: no session " + m.session, "session");
  Command command;
  switch (m.action) {
    case protocol::SessionControl::Action::kStart:
      command = session::StartCommand{};
      break;
    case protocol::SessionControl::Action::kPause:
      command = session::PauseCommand{};
      break;
    case protocol::SessionControl::Action::kResume:
      command = session::ResumeCommand{};
      break;
    case protocol::SessionControl::Action::kClose:
      command = session::CloseCommand{};
      break;
  }
  const std::string id = s->id;
  Execute(r, *s, std::move(command), [this, id](Request& req) {
    if (LiveSession* live = Find(id)) req.OkText(SessionJson(*live, req.who()));
  });
}

void ChoreographyService::OnSessionGet(const std::shared_ptr<Request>& r,
                                       const protocol::SessionGet& m) {
  const Principal who = r->who();
  if (who.role == Role::kEvaluator && who.session != m.session)
    return r->Fail(ErrorCode::kForbidden, "session: this invitation is for session " + who.session,
                   "session");
  LiveSession* s = Find(m.session);
  if (!s) return r->Fail(ErrorCode::kNotFound, "session: no session " + m.session, "session");
  r->OkText(SessionJson(*s, who));
}

void ChoreographyService::OnSpaceList(const std::shared_ptr<Request>& r) {
  auto names = spaces_->Names();
  if (!names.ok()) return r->Fail(ErrorCode::kInternal, names.error().message);
  json list = json::array();
  for (const std::string& name : *names) {
    auto loaded = spaces_->Named(name);
    if (!loaded.ok()) return r->Fail(ErrorCode::kInternal, loaded.error().message);
    const space::DanceSpace& ds = *(*loaded)->space;
    json limbs = json::array();
    for (std::size_t l = 0; l < ds.limbs().size(); ++l) {
      const space::Limb& limb = ds.limbs()[l];
      limbs.push_back({{"limb", limb.name},
                       {"free", limb.constraint == space::Constraint::kFree},
                       {"elements", ds.elements(static_cast<int>(l)).size()}});
    }
    json postures = json::array();
    for (const space::Posture& p : ds.postures())
      if (p.demonstration != 0) postures.push_back(p.id);
    json routines = json::array();
    for (const space::Routine& routine : ds.routines())
      routines.push_back({{"routine", routine.name},
                          {"steps", routine.steps.size()},
                          {"seconds", routine.steps.empty() ? 0.0 : routine.steps.back().time}});
    list.push_back({{"space", name},
                    {"limbs", limbs},
                    {"learned_postures", postures},
                    {"routines", routines}});
  }
  r->Ok({{"spaces", list}});
}

void ChoreographyService::OnSessionList(const std::shared_ptr<Request>& r) {
  json list = json::array();
  for (const auto& [id, s] : sessions_)
    list.push_back({{"session", id},
                    {"space", s->space_name},
                    {"phase", session::PhaseName(s->engine->phase())},
                    {"generation", s->engine->generation()},
                    {"generations", s->engine->config().generations},
                    {"panel", s->engine->panel().size()},
                    {"last_seq", s->durable_seq}});
  r->Ok({{"sessions", list}});
}

void ChoreographyService::OnInviteCreate(const std::shared_ptr<Request>& r,
                                         const protocol::InviteCreate& m) {
  if (!Find(m.session))
    return r->Fail(ErrorCode::kNotFound, "session: no session " + m.session, "session");
  const std::string token = NewToken();
  session::Invitation invitation{"e" + NewId(), m.session, m.name, HashToken(token), false};
  commits_->Submit(
      [this, invitation](store::Database&) { return write_journal_->CreateInvitation(invitation); },
      [this, r, invitation, token](Result<void> written) {
        completions_.Add([this, r, invitation, token, written] {
          if (!written.ok())
            return r->Fail(ErrorCode::kInternal,
                           "the invitation could not be stored (" + written.error().message + ")");
          invitations_.Admit(invitation);
          r->Ok({{"invite", invitation.id},
                 {"session", invitation.session},
                 {"name", invitation.name},
                 {"token", token},
                 {"url", options_.public_url + "/?token=" + token}});
        });
      });
}

void ChoreographyService::OnInviteRevoke(const std::shared_ptr<Request>& r,
                                         const protocol::InviteRevoke& m) {
  LiveSession* s = Find(m.session);
  if (!s) return r->Fail(ErrorCode::kNotFound, "session: no session " + m.session, "session");
  if (!invitations_.FindOpen(m.session, m.invite))
    return r->Fail(ErrorCode::kNotFound,
                   "invite: session " + m.session + " has no open invitation " + m.invite,
                   "invite");
  const std::string session = m.session, invite = m.invite;
  commits_->Submit(
      [this, session, invite](store::Database&) -> Result<void> {
        ODORI_ASSIGN_OR_RETURN(revoked, write_journal_->RevokeInvitation(session, invite));
        if (!revoked) return Error{"invite " + invite, "was revoked already"};
        return {};
      },
      [this, r, session, invite](Result<void> written) {
        completions_.Add([this, r, session, invite, written] {
          if (!written.ok())
            return r->Fail(ErrorCode::kInternal,
                           "the revocation could not be stored (" + written.error().message + ")");
          invitations_.Revoke(invite);
          // Its open connections end now.
          if (LiveSession* live = Find(session))
            live->subscribers.ForEvent(invite, [&](ClientLink& link) {
              if (link.principal.evaluator != invite) return;
              link.closing = true;
              link.Close(1008, "invitation revoked");
            });
          r->Ok({{"invite", invite}, {"session", session}, {"revoked", true}});
        });
      });
}

void ChoreographyService::OnScoreSubmit(const std::shared_ptr<Request>& r,
                                        const protocol::ScoreSubmit& m) {
  const Principal who = r->who();
  if (who.role != Role::kEvaluator)
    return r->Fail(ErrorCode::kForbidden, "scores come from evaluators, not operators");
  if (who.session != m.session)
    return r->Fail(ErrorCode::kForbidden, "session: this invitation is for session " + who.session,
                   "session");
  LiveSession* s = Find(m.session);
  if (!s) return r->Fail(ErrorCode::kNotFound, "session: no session " + m.session, "session");
  std::string reply = JsonWriter()
                          .BeginObject()
                          .Key("candidate")
                          .String(m.candidate)
                          .Key("score_id")
                          .String(m.score_id)
                          .Key("session")
                          .String(m.session)
                          .EndObject()
                          .Take();
  // The journaled command is the score's only copy (the export reads it from there).
  Execute(r, *s, session::ScoreCommand{who.evaluator, m},
          [reply = std::move(reply)](Request& req) { req.OkText(reply); });
}

void ChoreographyService::OnEventsResume(const std::shared_ptr<Request>& r,
                                         const protocol::EventsResume& m) {
  auto link = r->link();
  if (!link) return;
  const Principal& who = link->principal;
  if (who.role == Role::kEvaluator && who.session != m.session)
    return r->Fail(ErrorCode::kForbidden, "session: this invitation is for session " + who.session,
                   "session");
  LiveSession* s = Find(m.session);
  if (!s) return r->Fail(ErrorCode::kNotFound, "session: no session " + m.session, "session");
  if (m.after_seq > s->durable_seq)
    return r->Fail(ErrorCode::kBadRequest,
                   "after_seq: " + std::to_string(m.after_seq) +
                       " is beyond the session's last event (" + std::to_string(s->durable_seq) +
                       ")",
                   "after_seq");
  // At most half the outgoing queue per reply; the client asks again from `through`.
  const int page = std::max(1, options_.limits.max_queued_messages / 2);
  int sent = 0;
  std::int64_t through = m.after_seq;
  while (through < s->durable_seq && sent < page) {
    const SessionEvent& e = s->events[static_cast<std::size_t>(through)];
    ++through;
    if (!Visible(*link, e)) continue;
    Deliver(*link, s->id, e);
    ++sent;
  }
  const bool more = through < s->durable_seq;
  if (!more && link->sessions.insert(s->id).second) s->subscribers.Add(link);
  r->Ok({{"session", s->id},
         {"sent", sent},
         {"through", through},
         {"last_seq", s->durable_seq},
         {"more", more}});
}

std::vector<space::Posture> ChoreographyService::BestPostures(LiveSession& s) {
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

std::vector<space::Routine> ChoreographyService::BestRoutines(LiveSession& s) {
  std::vector<space::Routine> out;
  if (s.engine->history().empty() || s.engine->history().back().empty()) return out;
  const session::CandidateResult& best = s.engine->history().back().front();
  space::Routine r = session::DancedRoutine(best.genome, s.engine->config().routines.step,
                                            s.id + " " + best.candidate);
  r.id = s.space->space->NextId();
  out.push_back(std::move(r));
  return out;
}

// Each evaluator of the panel: its name, how far it is in this generation, its scores in all.
json ChoreographyService::EvaluatorsJson(const LiveSession& s) const {
  const std::map<std::string, std::string> names = invitations_.NamesIn(s.id);
  const session::SessionEngine& e = *s.engine;
  json evaluators = json::array();
  for (const std::string& evaluator : e.panel()) {
    const auto order = e.OrderOf(evaluator);
    const auto name = names.find(evaluator);
    evaluators.push_back({{"evaluator", evaluator},
                          {"name", name == names.end() ? "" : name->second},
                          {"revoked", invitations_.IsRevoked(evaluator)},
                          {"done", e.DoneBy(evaluator)},
                          {"of", order ? order->size() : 0},
                          {"scores", e.ScoresBy(evaluator)}});
    if (e.config().reference || e.config().repeats > 0) {
      const session::EvaluatorChecks c = e.ChecksOf(evaluator);
      evaluators.back()["checks"] = {{"reference_shown", c.reference_shown},
                                     {"reference_low", c.reference_low},
                                     {"repeats", c.repeats},
                                     {"repeat_difference", c.repeat_difference},
                                     {"flags", c.flags}};
    }
  }
  return evaluators;
}

namespace {

json Maybe(const std::optional<double>& x) { return x ? json(*x) : json(nullptr); }

// The agreement statistics of one table of ratings, null while undefined (fewer than two
// evaluators on a candidate, or no spread at all).
json AgreementOf(const session::RatingTable& t) {
  const session::AgreementStatistics s = session::AgreementOf(t);
  return {{"alpha", Maybe(s.alpha)},
          {"alpha_ordinal", Maybe(s.alpha_ordinal)},
          {"icc_single", Maybe(s.icc_single)},
          {"icc_average", Maybe(s.icc_average)},
          {"icc_candidates", s.icc_candidates}};
}

// The panel's agreement per generation and criterion (alpha keeps its plain interval value for
// the charts; `statistics` has all of them).
json AgreementJson(const session::SessionEngine& e) {
  json agreement = json::array();
  for (int g = 0; g <= e.generation(); ++g) {
    json alpha = json::object(), statistics = json::object();
    for (std::size_t c = 0; c < e.criteria().size(); ++c) {
      const json s = AgreementOf(e.Ratings(g, c));
      alpha[e.criteria()[c].name] = s["alpha"];
      statistics[e.criteria()[c].name] = s;
    }
    agreement.push_back({{"generation", g}, {"alpha", alpha}, {"statistics", statistics}});
  }
  return agreement;
}

// The same over the whole session: every generation's candidates as rows of one table.
json SessionAgreementJson(const session::SessionEngine& e) {
  json out = json::object();
  for (std::size_t c = 0; c < e.criteria().size(); ++c)
    out[e.criteria()[c].name] = AgreementOf(session::SessionRatings(e, c));
  return out;
}

// What the machine evaluator did, generation by generation: whether it was trusted to score
// alone, how the candidates were shared out, and how well it predicted the panel.
json MachineJson(const session::SessionEngine& e) {
  json generations = json::array();
  for (const session::MachineGeneration& m : e.machine_log())
    generations.push_back({{"generation", m.generation},
                           {"trusted", m.trusted},
                           {"share", m.share},
                           {"human", m.human},
                           {"machine", m.machine},
                           {"agreement", Maybe(m.agreement)},
                           {"rmse", Maybe(m.rmse)},
                           {"held_out", m.held_out}});
  std::size_t ratings = 0;
  for (const std::string& evaluator : e.panel()) ratings += e.ScoresBy(evaluator);
  return {{"threshold", e.config().machine.threshold},
          {"min_share", e.config().machine.min_share},
          {"pool", e.config().machine.pool},
          {"ahead", e.config().machine.ahead},
          {"learning", e.learning()},
          {"human_ratings", ratings},
          {"generations", generations}};
}

}  // namespace

std::string ChoreographyService::SessionJson(const LiveSession& s, const Principal& who) const {
  const session::SessionEngine& e = *s.engine;
  const space::DanceSpace& ds = *s.space->space;
  json criteria = json::array();
  for (const protocol::Criterion& c : e.criteria())
    criteria.push_back({{"name", c.name}, {"min", c.min}, {"max", c.max}});
  json limbs = json::array();
  for (int l : e.config().limbs) limbs.push_back(ds.limbs()[static_cast<std::size_t>(l)].name);
  json out{{"session", s.id},
           {"space", s.space_name},
           {"phase", session::PhaseName(e.phase())},
           {"generation", e.generation()},
           {"generations", e.config().generations},
           {"population", e.config().population},
           {"limbs", limbs},
           {"criteria", criteria},
           {"seed", e.config().seed},
           {"base", e.config().base},
           {"views", e.routine_rounds() ? json{"motion"} : json{"three-quarter", "front", "side"}},
           {"last_seq", s.durable_seq}};
  // A checked routine session's routines still being danced in physics: nobody sees them yet.
  if (e.routine_rounds() && e.config().routines.check) {
    out["checking"] = e.Unchecked().size();
    out["fallen"] = e.fallen();
  }
  json practice = json::array();
  int k = 0;
  const bool routines = e.routine_rounds() != nullptr;
  for (const space::Posture* p : PracticePostures(ds, e.config()))
    practice.push_back(
        {{"item", p->id}, {"image", ImageUrl(s.id, "practice-" + std::to_string(++k), routines)}});
  out["practice"] = practice;
  json candidates = json::array();
  if (who.role == Role::kEvaluator) {
    // Its own candidates, in its own order, and which it has scored.
    if (auto order = e.OrderOf(who.evaluator))
      for (const std::string& c : *order)
        candidates.push_back({{"candidate", c},
                              {"image", ImageUrl(s.id, c, routines)},
                              {"scored", e.HasScored(who.evaluator, c)}});
  } else {
    for (const auto& [c, genome] : e.candidates()) {
      candidates.push_back({{"candidate", c},
                            {e.routine_rounds() ? "postures" : "elements", genome},
                            {"image", ImageUrl(s.id, c, routines)}});
      if (e.config().machine.enabled)
        candidates.back()["scored_by"] = e.MachineScores(c) ? "machine" : "panel";
    }
    out["panel"] = e.panel();
    if (e.config().machine.enabled) out["machine"] = MachineJson(e);
    json best = json::array();
    for (std::size_t g = 0; g < e.history().size(); ++g)
      if (!e.history()[g].empty())
        best.push_back({{"generation", g},
                        {"candidate", e.history()[g].front().candidate},
                        {"fitness", e.history()[g].front().fitness}});
    out["best"] = best;
    out["evaluators"] = EvaluatorsJson(s);
    out["agreement"] = AgreementJson(e);
    out["panel_agreement"] = SessionAgreementJson(e);
  }
  out["candidates"] = candidates;
  if (e.routine_rounds()) {
    const session::RoutineRoundsConfig& r = e.config().routines;
    out["routines"] = {{"length", r.length}, {"tau", r.tau},   {"alpha", r.alpha},
                       {"gamma", r.gamma},   {"step", r.step}, {"smoothness", r.smoothness},
                       {"warmup", r.warmup}};
  }
  return out.dump();
}

Result<std::string> ChoreographyService::PrepareDemo(const std::string& evaluator_name) {
  if (sessions_.empty()) {
    ODORI_ASSIGN_OR_RETURN(names, spaces_->Names());
    if (names.empty()) return Error{"demo", "the database holds no space to run a session on"};
    ODORI_ASSIGN_OR_RETURN(loaded, spaces_->Named(names.front()));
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
    const std::string id = "s" + std::to_string(next_session_++);
    ODORI_ASSIGN_OR_RETURN(screen, spaces_->ScreenFor(*loaded, config));
    ODORI_ASSIGN_OR_RETURN(engine, session::SessionEngine::Create(id, ds, config, std::move(screen)));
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
  const std::string sid = sessions_.begin()->first;
  const std::string token = NewToken();
  session::Invitation invitation{"e" + NewId(), sid, evaluator_name, HashToken(token), false};
  ODORI_TRY(read_journal_->CreateInvitation(invitation));
  invitations_.Admit(invitation);
  return options_.public_url + "/?token=" + token;
}

}  // namespace odori::service
