#include "server/service/http_handlers.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <nlohmann/json.hpp>

#include "renders/render_service.h"
#include "server/service/candidate_images.h"
#include "server/session/session_export.h"
#include "server/space/robot_pose.h"

namespace odori::service {
namespace {

using nlohmann::json;

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

void HttpHandlers::GetRender(std::string_view token, std::string_view id, std::string_view format,
                             const PictureQuery& query, std::function<void(HttpReply)> done) {
  const std::string_view view_name = query.view;
  const double started = Now();
  auto who = parts_.invitations.Authenticate(token);
  if (!who.ok()) return done({401, "text/plain; charset=utf-8", "token: " + who.error().message});
  const std::size_t dot = id.find('.');
  if (dot == std::string_view::npos)
    return done({404, "text/plain; charset=utf-8", "no such render: " + std::string(id)});
  const std::string sid(id.substr(0, dot)), cid(id.substr(dot + 1));
  if (who->role == Role::kEvaluator && who->session != sid)
    return done({403, "text/plain; charset=utf-8",
                 "this invitation is for session " + who->session + ", not " + sid});
  LiveSession* s = parts_.host.Find(sid);
  if (!s) return done({404, "text/plain; charset=utf-8", "no session " + sid});
  const bool routines = s->engine->routine_rounds() != nullptr;
  // Routines danced to music are videos with its sound; without music, animated pictures.
  const std::string video = s->engine->config().routines.music.empty() ? "webp" : "mp4";
  if (routines ? format != video && format != "json" : format != "png")
    return done({404, "text/plain; charset=utf-8",
                 "session " + sid + "'s candidates are " +
                     (routines ? "routines, shown as <candidate>." + video +
                                     " (and <candidate>.json, how the robot danced it)"
                               : std::string("postures, shown as <candidate>.png"))});
  if (routines) {
    if (format == "json" && who->role != Role::kOperator)
      return done({403, "text/plain; charset=utf-8", "playback reports are for operators"});
    const session::Genome* routine = s->engine->GenomeOf(cid);
    if (!routine || (who->role == Role::kEvaluator && s->engine->Withheld(cid)))
      return done(
          {404, "text/plain; charset=utf-8", "session " + sid + " has no candidate " + cid});
    return parts_.pictures.DrawRoutine(*s, cid, *routine, format == video, std::move(done));
  }
  auto view = renders::ParseView(view_name.empty() ? parts_.pictures.default_view() : view_name);
  if (!view)
    return done({400, "text/plain; charset=utf-8",
                 "view: must be front, side, three-quarter or top, not " + std::string(view_name)});
  auto size = ParsePictureSize(query.width, query.height, parts_.pictures.default_size());
  if (!size.ok()) return done({400, "text/plain; charset=utf-8", size.error().ToString()});
  const session::Genome* genome = nullptr;
  bool practice = false;
  std::vector<session::Genome> frame;
  auto no_candidate = [&](const std::string& c) {
    return HttpReply{404, "text/plain; charset=utf-8", "session " + sid + " has no candidate " + c};
  };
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
  // The base posture, drawn as plainly as a practice item: evaluators compare candidates with
  // it, framed as the candidate beside it is.
  if (cid == "base") {
    if (const space::Posture* base = s->space->space->FindPosture(s->engine->config().base))
      genome = &base->elements;
    practice = true;
    if (!query.frame.empty()) {
      const session::Genome* beside = s->engine->GenomeOf(query.frame);
      if (!beside) return done(no_candidate(query.frame));
      frame = CandidatePictures::FramedWith(*s, *beside);
    }
  }
  // The learned elements an imagined candidate came from, drawn plainly and framed like it.
  std::optional<session::Genome> parents;
  if (cid.rfind("parent-", 0) == 0) {
    const session::Genome* child = s->engine->GenomeOf(cid.substr(7));
    if (!child) return done(no_candidate(cid.substr(7)));
    parents = LearnedParents(*s->space->space, *child);
    if (!parents)
      return done({404, "text/plain; charset=utf-8",
                   "candidate " + cid.substr(7) + " of session " + sid +
                       " has no imagined element, so no learned parent"});
    genome = &*parents;
    frame = CandidatePictures::FramedWith(*s, *child);
    practice = true;
  }
  if (!genome) {
    genome = s->engine->GenomeOf(cid);
    if (genome) frame = CandidatePictures::FramedWith(*s, *genome);
  }
  if (!genome) return done(no_candidate(cid));
  if (!parts_.pictures.drawing())
    return done({503, "text/plain; charset=utf-8", "rendering is off on this server"});
  parts_.pictures.DrawPosture(*s, *genome, *view, *size, frame, !practice, started,
                              std::move(done));
}

void HttpHandlers::GetRoutine(std::string_view token, std::string_view space_name,
                              std::string_view routine_name, std::string_view file,
                              std::function<void(HttpReply)> done) {
  auto who = parts_.invitations.Authenticate(token);
  if (!who.ok()) return done({401, "text/plain; charset=utf-8", "token: " + who.error().message});
  if (who->role != Role::kOperator)
    return done({403, "text/plain; charset=utf-8", "routine playback is for operators"});
  if (file != "webp" && file != "json")
    return done({404, "text/plain; charset=utf-8",
                 "a routine is shown as <name>.webp (video) or <name>.json (balance report)"});
  auto loaded = parts_.spaces.Named(std::string(space_name));
  if (!loaded.ok()) return done({404, "text/plain; charset=utf-8", loaded.error().message});
  const space::DanceSpace& ds = *(*loaded)->space;
  const space::Routine* routine = ds.FindRoutine(std::string(routine_name));
  if (!routine)
    return done({404, "text/plain; charset=utf-8",
                 "space " + ds.name() + " has no routine " + std::string(routine_name)});
  const robot::RobotModel& model = (*loaded)->robot->model;
  auto keyposes = space::RoutineKeyposes(ds, model, *routine);
  if (!keyposes.ok()) return done({422, "text/plain; charset=utf-8", keyposes.error().ToString()});
  RoutineShowcase::Job job;
  job.key = ds.name() + "/" + routine->name + "/" + std::to_string(routine->id);
  job.title = routine->name;
  job.space = ds.name();
  job.model = &model;
  job.keyposes = std::move(*keyposes);
  parts_.pictures.Show(std::move(job), file == "webp", std::move(done));
}

void HttpHandlers::GetExport(std::string_view token, std::string_view session,
                             std::string_view file, std::function<void(HttpReply)> done) {
  constexpr const char* kText = "text/plain; charset=utf-8";
  auto who = parts_.invitations.Authenticate(token);
  if (!who.ok()) return done({401, kText, "token: " + who.error().message});
  if (who->role != Role::kOperator) return done({403, kText, "exports are for operators"});
  const std::string sid(session);
  const LiveSession* found = parts_.host.Find(sid);
  if (!found) return done({404, kText, "no session " + sid});
  const session::SessionEngine& engine = *found->engine;
  if (file == "scores.csv") {
    // Everything acknowledged is committed, so the exporter's own connection sees it all.
    parts_.exporter.Post([this, sid, criteria = engine.criteria(), done = std::move(done)] {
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
      parts_.completions.Add([done, reply = std::move(reply)] { done(reply); });
    });
    return;
  }
  if (file == "report.json") {
    auto stored = parts_.host.Stored(sid);
    if (!stored.ok()) return done({500, kText, stored.error().message});
    if (!*stored) return done({404, kText, "session " + sid + " is not stored"});
    return done({200, "application/json", session::ReportJson(**stored, engine)});
  }
  done({404, kText, "no export " + std::string(file) + " (there are scores.csv and report.json)"});
}

HttpReply HttpHandlers::Health() const {
  return {200, "application/json",
          json{{"status", "ok"},
               {"server", server_name_},
               {"sessions", parts_.host.sessions().size()},
               {"connections", parts_.metrics.open_connections()}}
              .dump()};
}

HttpReply HttpHandlers::MetricsPage() const {
  Metrics::Gauges g;
  g.sessions = parts_.host.sessions().size();
  if (parts_.renders) {
    const renders::RenderMetrics m = parts_.renders->metrics();
    g.render_queue = m.queue_length;
    g.render_in_flight = m.in_flight;
    g.rendered = m.rendered;
    g.render_cache_hits = m.cache_hits;
    g.render_worker_processes = m.worker_processes;
  }
  const RoutineShowcase::Stats shown = parts_.showcase.stats();
  g.routines_danced = shown.danced;
  g.routine_cache_bytes = shown.kept_bytes;
  g.routine_dance_seconds = shown.dance_seconds;
  g.routine_render_seconds = shown.render_seconds;
  const store::CommitQueue::Stats c = parts_.host.commit_stats();
  g.commit_waiting = c.waiting;
  g.commits = c.transactions;
  g.committed_writes = c.writes;
  g.commit_seconds = c.commit_seconds;
  g.writer_checkpoint_seconds = c.writer_checkpoint_seconds;
  return {200, "text/plain; version=0.0.4; charset=utf-8", parts_.metrics.Text(g)};
}

}  // namespace odori::service
