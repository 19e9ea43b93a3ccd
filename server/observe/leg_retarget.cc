#include "server/observe/leg_retarget.h"

#include <algorithm>
#include <string>

#include "sim/robot/inverse_kinematics.h"

namespace odori::observe {

LegSolution SolveLegs(const robot::RobotModel& nao, const DancerFeet& feet, Eigen::VectorXd* q) {
  LegSolution solution;
  const Eigen::VectorXd zero = nao.ZeroConfiguration();
  for (const char* side : {"L", "R"}) {
    const std::string s(side);
    auto child = [&](const std::string& joint) {
      return nao.joints()[static_cast<std::size_t>(*nao.FindJoint(s + joint))].child_link;
    };
    // NAO's hip is where its leg's first joint is; its ankle frame is after AnkleRoll.
    const int pelvis = child("HipYawPitch"), ankle = child("AnkleRoll");
    const Eigen::Vector3d hip =
        robot::PoseAlongPath(nao, robot::PathFromRoot(nao, pelvis), zero).translation();
    const double nao_leg =
        (robot::PoseAlongPath(nao, robot::PathFromRoot(nao, ankle), zero).translation() - hip)
            .norm();
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.linear() = feet.R_body_ground;
    target.translation() =
        hip + (s == "L" ? feet.left_ankle : feet.right_ankle) * (nao_leg / feet.leg_length);
    std::vector<int> moved;
    for (const char* joint : {"HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll"})
      moved.push_back(*nao.FindPosition(s + joint));
    const robot::IkResult r = robot::SolveLinkPose(nao, ankle, target, moved, q);
    solution.position_error = std::max(solution.position_error, r.position_error);
    solution.rotation_error = std::max(solution.rotation_error, r.rotation_error);
  }
  return solution;
}

}  // namespace odori::observe
