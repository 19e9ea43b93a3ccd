#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/result.h"
#include "renders/render_service.h"
#include "renders/video_writer.h"

namespace odori::renders {

/// One picture of a video: a configuration, and where the root link is when the frame comes
/// from a simulation (otherwise the robot stands on the floor).
struct VideoFrame {
  Eigen::VectorXd q;
  std::optional<Eigen::Isometry3d> X_WRoot;
};

/// How a routine becomes moving pictures.
struct RoutineVideo {
  View view = View::kThreeQuarter;
  RenderSettings settings;
  double fps = 25.0;
  std::string caption;  ///< drawn on every frame
};

/// Renders every frame through the service (frames in parallel, written in order) into `writer`,
/// with one camera that frames the whole motion. `progress(done, total)` is called as frames are
/// written. Returns the number of frames; nothing is left on disk on an Error.
Result<int> RenderVideo(RenderService& service, const std::string& robot_key,
                        const robot::RobotModel& model, const std::vector<VideoFrame>& frames,
                        const RoutineVideo& video, VideoWriter* writer,
                        const std::function<void(int, int)>& progress = {});

}  // namespace odori::renders
