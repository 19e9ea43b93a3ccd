#pragma once

#include <Eigen/Core>

namespace odori::robot {

/// A configuration (RobotModel q layout) the robot reaches at a time (s), at rest.
struct Keypose {
  double time = 0.0;
  Eigen::VectorXd q;
};

}  // namespace odori::robot
