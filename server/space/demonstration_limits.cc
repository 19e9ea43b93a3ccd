#include "server/space/demonstration_limits.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/text.h"

namespace odori::space {

Result<std::optional<int>> ResolveDemonstrationJoint(const robot::RobotModel& robot,
                                                     const std::string& name,
                                                     const std::string& where,
                                                     const ReadOptions& options,
                                                     DemonstrationAdjustments* adjustments) {
  auto j = robot.FindJoint(name);
  if (j && robot.joints()[*j].movable()) return std::optional<int>(*j);
  if (options.strict)
    return Fail(where, "unknown joint '" + name + "' (robot '" + robot.name() + "')");
  auto& skipped = adjustments->skipped_joints;
  if (std::find(skipped.begin(), skipped.end(), name) == skipped.end()) skipped.push_back(name);
  return std::optional<int>();
}

namespace {

// Where a column's values may lie: the robot's limits (robot units) and, for a joint of the
// space, its domain (space units), which LoadSpaceConfig keeps inside the robot's limits.
struct ColumnBounds {
  const robot::Joint* joint = nullptr;
  Unit unit = Unit::kDegree;
  double lower = 0.0;  // the tighter bound, space units
  double upper = 0.0;
};

ColumnBounds BoundsOf(const robot::Joint& joint, const SpaceDefinition& space) {
  ColumnBounds b;
  b.joint = &joint;
  const auto k = space.FindJoint(joint.name);
  if (k) b.unit = space.joints[*k].unit;
  b.lower = FromRobot(b.unit, joint.lower);
  b.upper = FromRobot(b.unit, joint.upper);
  if (k) {
    b.lower = std::max(b.lower, space.joints[*k].lower);
    b.upper = std::min(b.upper, space.joints[*k].upper);
  }
  return b;
}

}  // namespace

Result<void> ConformPoses(Demonstration* d, const robot::RobotModel& robot,
                          const SpaceDefinition& space, const ReadOptions& options,
                          const std::function<std::string(std::size_t)>& where) {
  if (d->poses.empty()) return Fail(d->source, "demonstration has no poses");
  std::vector<ColumnBounds> bounds;
  for (const std::string& name : d->joints)
    bounds.push_back(BoundsOf(robot.joints()[*robot.FindJoint(name)], space));
  std::vector<JointClamp> clamps(d->joints.size());
  for (std::size_t c = 0; c < d->joints.size(); ++c) {
    clamps[c].joint = d->joints[c];
    clamps[c].unit = bounds[c].unit;
  }

  for (std::size_t p = 0; p < d->poses.size(); ++p) {
    DemoPose& pose = d->poses[p];
    if (!std::isfinite(pose.time) || pose.time < 0.0)
      return Fail(where(p) + ", time", "must be a finite number >= 0 seconds");
    if (p > 0 && !(pose.time > d->poses[p - 1].time))
      return Fail(where(p) + ", time", "times must increase strictly (" + FormatNumber(pose.time) +
                                           " s after " + FormatNumber(d->poses[p - 1].time) +
                                           " s)");
    for (std::size_t c = 0; c < d->joints.size(); ++c) {
      if (!pose.defined[c]) continue;
      double& v = pose.values[c];
      const ColumnBounds& b = bounds[c];
      const robot::Joint& j = *b.joint;
      if (!std::isfinite(v)) return Fail(where(p) + ", " + j.name, "value is not a finite number");
      ++clamps[c].values;
      const bool past_robot =
          v < j.lower - kRobotLimitTolerance || v > j.upper + kRobotLimitTolerance;
      if (options.strict) {
        if (past_robot)
          return Fail(where(p) + ", " + j.name, FormatNumber(v) + " is outside the joint limits [" +
                                                    FormatNumber(j.lower) + ", " +
                                                    FormatNumber(j.upper) + "]");
        continue;
      }
      // Onto the tighter bound; reported unless it was on the bound already, to within the
      // robot's tolerance and the domain's precision.
      const double s = FromRobot(b.unit, v);
      const double bound = std::clamp(s, b.lower, b.upper);
      const double excess = std::abs(s - bound);
      if (excess == 0.0) continue;
      v = ToRobot(b.unit, bound);
      if (!past_robot && excess < kDomainPrecision) continue;
      ++clamps[c].clamped;
      clamps[c].largest_excess = std::max(clamps[c].largest_excess, excess);
    }
  }
  for (JointClamp& clamp : clamps)
    if (clamp.clamped > 0) d->adjustments.clamped.push_back(std::move(clamp));
  return {};
}

std::string DescribeClamp(const JointClamp& clamp) {
  char excess[32];
  std::snprintf(excess, sizeof excess, "%.3g", clamp.largest_excess);
  return clamp.joint + ": " + std::to_string(clamp.clamped) + " of " +
         std::to_string(clamp.values) + " values clamped, by up to " + excess + " " +
         std::string(UnitName(clamp.unit));
}

}  // namespace odori::space
