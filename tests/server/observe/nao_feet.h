#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <vector>

#include "sim/balance/support.h"
#include "sim/robot/kinematics.h"
#include "sim/robot/robot_model.h"

namespace odori::observe::testing {

/// How NAO stands in configuration q on flat ground, as the balance planner will see it.
inline balance::Stance StandOnGround(const robot::RobotModel& nao, const Eigen::VectorXd& q) {
  auto feet = balance::FindFeet(nao);
  EXPECT_TRUE(feet.ok()) << feet.error().ToString();
  robot::KinematicsData data(nao);
  return balance::PlaceOnGround(nao, *feet, q, &data);
}

}  // namespace odori::observe::testing
