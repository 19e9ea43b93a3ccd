#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "common/result.h"
#include "renders/render_service.h"
#include "renders/video_writer.h"

namespace odori::renders {

/// A configuration at a time (seconds).
struct Keypose {
  double time = 0.0;
  Eigen::VectorXd q;
};

/// Configurations at `fps` from the first keypose's time to the last's, joint values interpolated
/// linearly between keyposes (until trajectories under joint limits replace it).
/// Error if times do not increase or fps is not positive.
Result<std::vector<Eigen::VectorXd>> SampleKeyposes(const std::vector<Keypose>& keyposes,
                                                    double fps);

/// How a routine becomes moving pictures.
struct RoutineVideo {
  View view = View::kThreeQuarter;
  RenderSettings settings;
  double fps = 25.0;
  std::string caption;  ///< drawn on every frame
};

/// Renders every frame through the service (frames in parallel, written in order) into `writer`,
/// with one camera that frames the whole routine. `progress(done, total)` is called as frames are
/// written. Returns the number of frames; nothing is left on disk on an Error.
Result<int> RenderRoutineVideo(RenderService& service, const std::string& robot_key,
                               const robot::RobotModel& model, const std::vector<Keypose>& keyposes,
                               const RoutineVideo& video, VideoWriter* writer,
                               const std::function<void(int, int)>& progress = {});

}  // namespace odori::renders
