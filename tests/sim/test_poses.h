#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim/balance/support.h"
#include "tests/sim/robot/test_robot.h"

namespace odori::sim::testing {

using robot::testing::Nao;

/// NAO standing straight: the zero pose moved into every joint's range (the elbow rolls stop
/// short of 0).
inline Eigen::VectorXd Standing() {
  Eigen::VectorXd q = Nao().ZeroConfiguration();
  Nao().ClampToLimits(&q);
  return q;
}

/// Sets one joint of a NAO configuration by name.
inline void Set(Eigen::VectorXd* q, const char* joint, double value) {
  (*q)[*Nao().FindPosition(joint)] = value;
}

/// NAO's feet, found once.
inline const std::vector<balance::Foot>& Feet() {
  static const std::vector<balance::Foot> feet = *balance::FindFeet(Nao());
  return feet;
}

}  // namespace odori::sim::testing
