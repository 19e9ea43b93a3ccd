#include "server/service/candidate_pictures.h"

#include <chrono>

#include "renders/render_service.h"
#include "server/session/routine_rounds.h"
#include "server/space/robot_pose.h"

namespace odori::service {
namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

void CandidatePictures::Prerender(const LiveSession& s) {
  if (!renders_) return;
  if (s.engine->routine_rounds()) {
    for (const auto& [cid, routine] : s.engine->candidates())
      DrawRoutine(s, cid, routine, true, [](HttpReply) {});
    return;
  }
  const renders::View view = renders::ParseView(view_).value_or(renders::View::kThreeQuarter);
  for (const auto& [cid, genome] : s.engine->candidates())
    DrawPosture(s, genome, view, true, Now(), [](HttpReply) {});
}

void CandidatePictures::DrawPosture(const LiveSession& s, const session::Genome& genome,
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
  job.view.settings.width = width_;
  job.view.settings.height = height_;
  // Tint what evolution changed: the evolving limbs whose element differs from the base.
  const space::Posture* base = ds.FindPosture(s.engine->config().base);
  for (int l : s.engine->config().limbs)
    if (highlight && base &&
        base->elements[static_cast<std::size_t>(l)] != genome[static_cast<std::size_t>(l)])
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

Result<RoutineShowcase::Job> CandidatePictures::RoutineJob(const LiveSession& s,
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

void CandidatePictures::DrawRoutine(const LiveSession& s, const std::string& candidate,
                                    const session::Genome& routine, bool video,
                                    std::function<void(HttpReply)> done) {
  auto job = RoutineJob(s, candidate, routine);
  if (!job.ok()) return done({500, "text/plain; charset=utf-8", job.error().ToString()});
  Show(std::move(*job), video, [this, done, started = Now()](HttpReply reply) {
    metrics_.RenderLatency(Now() - started);
    done(std::move(reply));
  });
}

void CandidatePictures::Show(RoutineShowcase::Job job, bool video,
                             std::function<void(HttpReply)> done) {
  showcase_.Submit(
      std::move(job),
      [this, done, video](const Result<RoutineShowing>& shown) {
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
      },
      video ? RoutineShowcase::Wanted::kVideo : RoutineShowcase::Wanted::kDance);
}

}  // namespace odori::service
