#include "renders/routine_render.h"

#include <cmath>
#include <deque>

namespace odori::renders {

Result<std::vector<Eigen::VectorXd>> SampleKeyposes(const std::vector<Keypose>& keyposes,
                                                    double fps) {
  if (keyposes.empty()) return Fail("routine", "has no keyposes");
  if (!(fps > 0)) return Fail("fps", "must be positive");
  for (std::size_t k = 1; k < keyposes.size(); ++k)
    if (!(keyposes[k].time > keyposes[k - 1].time))
      return Fail("routine, keypose " + std::to_string(k), "times must increase");
  const double start = keyposes.front().time, end = keyposes.back().time;
  const auto frames = static_cast<int>(std::floor((end - start) * fps + 1e-9)) + 1;
  std::vector<Eigen::VectorXd> out;
  out.reserve(static_cast<std::size_t>(frames));
  std::size_t k = 0;
  for (int f = 0; f < frames; ++f) {
    const double t = start + f / fps;
    while (k + 1 < keyposes.size() - 1 && keyposes[k + 1].time <= t) ++k;
    if (keyposes.size() == 1) {
      out.push_back(keyposes[0].q);
      continue;
    }
    const Keypose& a = keyposes[k];
    const Keypose& b = keyposes[k + 1];
    const double u = std::clamp((t - a.time) / (b.time - a.time), 0.0, 1.0);
    out.push_back((1.0 - u) * a.q + u * b.q);
  }
  return out;
}

Result<int> RenderRoutineVideo(RenderService& service, const std::string& robot_key,
                               const robot::RobotModel& model, const std::vector<Keypose>& keyposes,
                               const RoutineVideo& video, VideoWriter* writer,
                               const std::function<void(int, int)>& progress) {
  auto frames = SampleKeyposes(keyposes, video.fps);
  if (!frames.ok()) return frames.error();
  // One camera for the whole routine, framing every keypose, so the view does not swim.
  Eigen::AlignedBox3d bounds;
  for (const Keypose& k : keyposes) {
    auto scene = BuildScene(model, k.q);
    if (!scene.ok()) return scene.error();
    bounds.extend(scene->bounds);
  }
  const Camera camera = PresetCamera(
      video.view, bounds, static_cast<double>(video.settings.width) / video.settings.height);
  // A bounded window of frames in flight keeps memory flat for long routines.
  constexpr std::size_t kWindow = 8;
  std::deque<std::future<Result<RenderedImage>>> pending;
  const int total = static_cast<int>(frames->size());
  int submitted = 0, written = 0;
  while (written < total) {
    while (submitted < total && pending.size() < kWindow) {
      RenderJob job;
      job.robot_key = robot_key;
      job.model = &model;
      job.q = (*frames)[static_cast<std::size_t>(submitted++)];
      job.view.camera = camera;
      job.view.settings = video.settings;
      job.view.caption = video.caption;
      job.raw = true;
      pending.push_back(service.Submit(std::move(job)));
    }
    auto frame = pending.front().get();
    pending.pop_front();
    if (!frame.ok()) return Fail("frame " + std::to_string(written), frame.error().ToString());
    ODORI_TRY(writer->Add(*frame->pixels));
    ++written;
    if (progress) progress(written, total);
  }
  ODORI_TRY(writer->Finish());
  return total;
}

}  // namespace odori::renders
