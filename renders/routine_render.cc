#include "renders/routine_render.h"

#include <cmath>
#include <deque>

namespace odori::renders {

Result<int> RenderVideo(RenderService& service, const std::string& robot_key,
                        const robot::RobotModel& model, const std::vector<VideoFrame>& frames,
                        const RoutineVideo& video, VideoWriter* writer,
                        const std::function<void(int, int)>& progress) {
  if (frames.empty()) return Fail("video", "has no frames");
  // One camera for the whole motion, framing a spread of its frames, so the view does not swim.
  Eigen::AlignedBox3d bounds;
  const std::size_t stride = std::max<std::size_t>(1, frames.size() / 48);
  for (std::size_t f = 0; f < frames.size(); f += stride) {
    SceneOptions options;
    options.root_pose = frames[f].X_WRoot;
    auto scene = BuildScene(model, frames[f].q, options);
    if (!scene.ok()) return Fail("frame " + std::to_string(f), scene.error().ToString());
    bounds.extend(scene->bounds);
  }
  const Camera camera = PresetCamera(
      video.view, bounds, static_cast<double>(video.settings.width) / video.settings.height);
  // A bounded window of frames in flight keeps memory flat for long routines.
  constexpr std::size_t kWindow = 8;
  std::deque<std::future<Result<RenderedImage>>> pending;
  const int total = static_cast<int>(frames.size());
  int submitted = 0, written = 0;
  while (written < total) {
    while (submitted < total && pending.size() < kWindow) {
      RenderJob job;
      job.robot_key = robot_key;
      job.model = &model;
      const VideoFrame& frame = frames[static_cast<std::size_t>(submitted++)];
      job.q = frame.q;
      job.view.scene.root_pose = frame.X_WRoot;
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
