#pragma once

#include <functional>
#include <optional>
#include <string>

#include "common/result.h"
#include "server/space/dance_space.h"
#include "server/space/demonstration.h"
#include "sim/robot/robot_model.h"

namespace odori::space {

/// The precision of a space's domains (space units): LoadSpaceConfig rounds the robot's limits
/// inward to it, so a value on the robot's limit may lie up to this far outside the domain and
/// is still on its bound.
inline constexpr double kDomainPrecision = 0.01;

/// How far past the robot's limit (radians; fractions for hands) a value may lie and still be on
/// it: files round to a few decimals.
inline constexpr double kRobotLimitTolerance = 1e-6;

/// Resolves a joint a file names: its index among the robot's joints, or nullopt when the robot
/// has no movable joint of that name and `options` allow skipping (the name is added to
/// `adjustments->skipped_joints`, once). Error "unknown joint" naming `where` under
/// ReadOptions::strict.
Result<std::optional<int>> ResolveDemonstrationJoint(const robot::RobotModel& robot,
                                                     const std::string& name,
                                                     const std::string& where,
                                                     const ReadOptions& options,
                                                     DemonstrationAdjustments* adjustments);

/// Checks a parsed demonstration's poses, in place: at least one pose, times finite, >= 0 and
/// strictly increasing, values finite; values past the robot's limits are refused under
/// ReadOptions::strict (the space's domains are then left to Learn, which refuses too), and
/// otherwise clamped onto the tighter of the robot's limit and the space's domain, each joint's
/// clamps reported in `d->adjustments.clamped` (values on a bound to within its precision are
/// moved onto it without a report). `where(p)` names pose p in errors ("file:line (pose)").
Result<void> ConformPoses(Demonstration* d, const robot::RobotModel& robot,
                          const SpaceDefinition& space, const ReadOptions& options,
                          const std::function<std::string(std::size_t)>& where);

/// "LElbowRoll: 3 of 25 values clamped, by up to 2.01 deg": one line of a clamping report.
std::string DescribeClamp(const JointClamp& clamp);

}  // namespace odori::space
