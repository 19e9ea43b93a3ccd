#include "server/space/robot_pose.h"

namespace odori::space {

Result<Eigen::VectorXd> ToConfiguration(const DanceSpace& space, const robot::RobotModel& robot,
                                        const std::vector<double>& robot_values) {
  Eigen::VectorXd q = robot.ZeroConfiguration();
  for (std::size_t k = 0; k < space.joints().size(); ++k) {
    auto index = robot.FindPosition(space.joints()[k].name);
    if (!index)
      return Fail("space '" + space.name() + "'", "joint '" + space.joints()[k].name +
                                                      "' is not a movable joint of robot '" +
                                                      robot.name() + "'");
    q[*index] = robot_values[k];
  }
  robot.ApplyMimic(&q);
  return q;
}

std::vector<double> ElementInPosture(const DanceSpace& space, const ElementRef& element,
                                     const Posture& base) {
  std::vector<double> values = space.PostureRobotValues(base);
  const Limb& limb = space.limbs()[element.limb];
  const auto v = space.elements(element.limb).values(element.row);
  for (std::size_t j = 0; j < limb.joints.size(); ++j) {
    const JointDomain& k = space.joints()[limb.joints[j]];
    values[limb.joints[j]] = ToRobot(k.unit, v[j]);
  }
  return values;
}

Result<std::vector<robot::Keypose>> RoutineKeyposes(const DanceSpace& space,
                                                    const robot::RobotModel& robot,
                                                    const Routine& routine) {
  std::vector<robot::Keypose> keyposes;
  for (const RoutineStep& step : routine.steps) {
    const Posture* p = space.FindPosture(step.posture);
    if (!p)
      return Error{"routine '" + routine.name + "'",
                   "names missing posture " + std::to_string(step.posture)};
    auto q = ToConfiguration(space, robot, space.PostureRobotValues(*p));
    if (!q.ok()) return q.error();
    keyposes.push_back({step.time, std::move(*q)});
  }
  return keyposes;
}

}  // namespace odori::space
