#include "server/service/candidate_pictures.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "renders/render_service.h"
#include "server/service/candidate_images.h"
#include "server/session/routine_rounds.h"
#include "server/space/robot_pose.h"
#include "sim/motion/retime.h"

namespace odori::service {
namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// A side in pixels: digits only, within the limits; nullopt otherwise.
std::optional<int> Side(std::string_view text) {
  int n = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() ||
      n < kMinPictureSide || n > kMaxPictureSide)
    return std::nullopt;
  return n;
}

}  // namespace

Result<PictureSize> ParsePictureSize(std::string_view w, std::string_view h, PictureSize fallback) {
  const std::string limits =
      std::to_string(kMinPictureSide) + " to " + std::to_string(kMaxPictureSide);
  std::optional<int> width, height;
  if (!w.empty() && !(width = Side(w)))
    return Fail("w", "must be a whole number of pixels from " + limits + ", not '" +
                         std::string(w.substr(0, 20)) + "'");
  if (!h.empty() && !(height = Side(h)))
    return Fail("h", "must be a whole number of pixels from " + limits + ", not '" +
                         std::string(h.substr(0, 20)) + "'");
  // One side alone: the other follows the default aspect ratio.
  const double aspect = static_cast<double>(fallback.width) / fallback.height;
  auto held = [](double side) {
    return std::clamp(static_cast<int>(std::lround(side)), kMinPictureSide, kMaxPictureSide);
  };
  if (width && !height) height = held(*width / aspect);
  if (height && !width) width = held(*height * aspect);
  if (!width) return fallback;
  return PictureSize{*width, *height};
}

std::vector<session::Genome> CandidatePictures::FramedWith(const LiveSession& s,
                                                           const session::Genome& candidate) {
  std::vector<session::Genome> frame{candidate};
  if (const space::Posture* base = s.space->space->FindPosture(s.engine->config().base))
    frame.push_back(base->elements);
  if (auto parents = LearnedParents(*s.space->space, candidate))
    frame.push_back(std::move(*parents));
  return frame;
}

void CandidatePictures::Prerender(const LiveSession& s) {
  if (!renders_) return;
  if (s.engine->routine_rounds()) {
    for (const auto& [cid, routine] : s.engine->candidates())
      DrawRoutine(s, cid, routine, true, [](HttpReply) {});
    return;
  }
  const renders::View view = renders::ParseView(view_).value_or(renders::View::kThreeQuarter);
  for (const auto& [cid, genome] : s.engine->candidates())
    DrawPosture(s, genome, view, default_size(), FramedWith(s, genome), true, Now(),
                [](HttpReply) {});
}

void CandidatePictures::DrawPosture(const LiveSession& s, const session::Genome& genome,
                                    renders::View view, PictureSize size,
                                    const std::vector<session::Genome>& frame, bool highlight,
                                    double started, std::function<void(HttpReply)> done) {
  const space::DanceSpace& ds = *s.space->space;
  const robot::RobotModel& model = s.space->robot->model;
  auto configuration = [&](const session::Genome& g) {
    space::Posture posture;
    posture.elements = g;
    return space::ToConfiguration(ds, model, ds.PostureRobotValues(posture));
  };
  auto q = configuration(genome);
  if (!q.ok()) return done({500, "text/plain; charset=utf-8", q.error().message});
  renders::RenderJob job;
  job.robot_key = s.space_name;
  job.model = &model;
  job.q = std::move(*q);
  job.view.view = view;
  job.view.settings.width = size.width;
  job.view.settings.height = size.height;
  // One box for the postures shown together: the same camera, the same scale.
  for (const session::Genome& other : frame) {
    auto q_other = configuration(other);
    if (!q_other.ok()) continue;
    auto scene = renders::BuildScene(model, *q_other);
    if (!scene.ok()) continue;
    job.view.frame = job.view.frame ? job.view.frame->merged(scene->bounds) : scene->bounds;
  }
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
  const session::RoutineRoundsConfig& config = s.engine->config().routines;
  const space::Routine r = session::DancedRoutine(routine, config.step, s.id + " " + candidate);
  ODORI_ASSIGN_OR_RETURN(keyposes, space::RoutineKeyposes(ds, s.space->robot->model, r));
  RoutineShowcase::Job job;
  if (!config.music.empty()) {
    // Posture i on beat i of the journaled beats: the same dance whether or not the song is
    // still there; the song only gives the video its sound.
    std::vector<double> times;
    for (const robot::Keypose& k : keyposes) times.push_back(k.time);
    ODORI_ASSIGN_OR_RETURN(on_beats, motion::RetimeToBeats(times, config.beats, 1));
    for (std::size_t k = 0; k < keyposes.size(); ++k) keyposes[k].time = on_beats[k];
    job.music_beats = config.beats;
    if (music_) {
      auto song = music_->Open(config.music);
      if (song.ok())
        job.music = *song;
      else
        std::fprintf(stderr, "odori: session %s danced without its sound: %s\n", s.id.c_str(),
                     song.error().ToString().c_str());
    }
  }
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
        else if (video && shown->webp.empty() && shown->mp4.empty())
          reply = {503, "text/plain; charset=utf-8", "rendering is off on this server"};
        else if (video && !shown->mp4.empty())
          reply = {200, "video/mp4", shown->mp4};
        else if (video)
          reply = {200, "image/webp", shown->webp};
        else
          reply = {200, "application/json", shown->report_json};
        completions_.Add([done, reply = std::move(reply)] { done(reply); });
      },
      video ? RoutineShowcase::Wanted::kVideo : RoutineShowcase::Wanted::kDance);
}

}  // namespace odori::service
