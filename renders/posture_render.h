#pragma once

#include <optional>
#include <string>

#include "common/result.h"
#include "renders/image.h"
#include "renders/renderer.h"
#include "renders/scene_renderer.h"
#include "renders/scene.h"
#include "sim/robot/robot_model.h"

namespace odori::renders {

/// How to picture one posture.
struct PostureView {
  View view = View::kFront;
  std::optional<Camera> camera;  ///< any camera; overrides the preset view
  RenderSettings settings;
  SceneOptions scene;  ///< e.g. joints to highlight
  /// The box preset cameras frame (world, metres, the robot on the floor as BuildScene puts
  /// it), grown to hold this posture; the posture's own bounds when unset. Pictures of several
  /// postures given the same box show them at the same scale.
  std::optional<Eigen::AlignedBox3d> frame;
  /// Front, side and three-quarter views side by side, labelled; each panel is a third of the
  /// requested width.
  bool sheet = false;
  std::string caption;
};

/// Renders the robot at configuration q (radians; hands as fractions). Errors name a bad joint
/// value or setting; nothing is drawn for bad input.
Result<Image> RenderPosture(SceneRenderer& renderer, const robot::RobotModel& model,
                            const Eigen::VectorXd& q, const PostureView& view);

}  // namespace odori::renders
