#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/result.h"
#include "server/space/dance_space.h"
#include "sim/robot/keypose.h"
#include "sim/robot/robot_model.h"

namespace odori::space {

/// The robot configuration q (radians; hand fractions) for values of the space's joints in robot
/// units (as DanceSpace::PostureRobotValues gives them). Robot joints outside the space stay at
/// 0; mimic joints follow their masters. Error if a space joint is not a movable robot joint.
Result<Eigen::VectorXd> ToConfiguration(const DanceSpace& space, const robot::RobotModel& robot,
                                        const std::vector<double>& robot_values);

/// A routine's steps as robot keyposes (its postures' configurations at the steps' times).
/// Error naming the routine and the posture it lacks, or what ToConfiguration rejects.
Result<std::vector<robot::Keypose>> RoutineKeyposes(const DanceSpace& space,
                                                    const robot::RobotModel& robot,
                                                    const Routine& routine);

/// Robot-unit values of every space joint for one element shown in a posture: the element's limb
/// takes the element's values, the other limbs those of `base`.
std::vector<double> ElementInPosture(const DanceSpace& space, const ElementRef& element,
                                     const Posture& base);

}  // namespace odori::space
