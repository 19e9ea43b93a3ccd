#include "server/observe/leg_retarget.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "sim/robot/inverse_kinematics.h"

namespace odori::observe {
namespace {

// How far the soles of q are from both lying flat on one floor whose up is R_body_ground's z.
void MeasureFloor(const robot::RobotModel& nao, const Eigen::Matrix3d& R_body_ground,
                  const Eigen::VectorXd& q, LegSolution* solution) {
  const Eigen::Vector3d up = R_body_ground.col(2);
  double height[2];
  solution->tilt_error = 0.0;
  for (int side = 0; side < 2; ++side) {
    const std::string joint = side == 0 ? "LAnkleRoll" : "RAnkleRoll";
    const int ankle = nao.joints()[static_cast<std::size_t>(*nao.FindJoint(joint))].child_link;
    const Eigen::Isometry3d X_BA = robot::PoseAlongPath(nao, robot::PathFromRoot(nao, ankle), q);
    height[side] = up.dot(X_BA.translation());
    solution->tilt_error = std::max(solution->tilt_error,
                                    std::acos(std::clamp(up.dot(X_BA.linear().col(2)), -1.0, 1.0)));
  }
  solution->level_error = std::abs(height[0] - height[1]);
}

}  // namespace

LegSolution SolveLegs(const robot::RobotModel& nao, const DancerFeet& feet, Eigen::VectorXd* q) {
  LegSolution solution;
  const Eigen::VectorXd zero = nao.ZeroConfiguration();
  struct Leg {
    int ankle = -1;
    Eigen::Vector3d hip, from_hip;
    double length = 0.0;
    std::vector<int> moved;
  };
  Leg legs[2];
  for (int side = 0; side < 2; ++side) {
    const std::string s = side == 0 ? "L" : "R";
    auto child = [&](const std::string& joint) {
      return nao.joints()[static_cast<std::size_t>(*nao.FindJoint(s + joint))].child_link;
    };
    // NAO's hip is where its leg's first joint is; its ankle frame is after AnkleRoll.
    Leg& leg = legs[side];
    leg.ankle = child("AnkleRoll");
    leg.hip = robot::PoseAlongPath(nao, robot::PathFromRoot(nao, child("HipYawPitch")), zero)
                  .translation();
    leg.length =
        (robot::PoseAlongPath(nao, robot::PathFromRoot(nao, leg.ankle), zero).translation() -
         leg.hip)
            .norm();
    leg.from_hip =
        (side == 0 ? feet.left_ankle : feet.right_ankle) * (leg.length / feet.leg_length);
    for (const char* joint : {"HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll"})
      leg.moved.push_back(*nao.FindPosition(s + joint));
  }
  if (feet.floor_depth > 0) {
    // One floor for both soles: each ankle's offset along it, then down to it, at a depth both
    // legs reach.
    const Eigen::Vector3d up = feet.R_body_ground.col(2);
    const Eigen::Vector3d middle = 0.5 * (legs[0].hip + legs[1].hip);
    const double length = std::min(legs[0].length, legs[1].length);
    double depth = feet.floor_depth * (length / feet.leg_length);
    for (Leg& leg : legs) {
      Eigen::Vector3d along = leg.from_hip - leg.from_hip.dot(up) * up;
      const double reach = feet.max_depth * length;
      if (along.norm() > 0.8 * reach) along *= 0.8 * reach / along.norm();
      leg.from_hip = along;
      // The hip's height over the floor is depth + up . (hip - middle): within reach.
      depth = std::min(depth,
                       std::sqrt(reach * reach - along.squaredNorm()) - up.dot(leg.hip - middle));
    }
    depth = std::max(depth, feet.min_depth * length);
    for (Leg& leg : legs) leg.from_hip -= (depth + up.dot(leg.hip - middle)) * up;
  }
  for (Leg& leg : legs) {
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.linear() = feet.R_body_ground;
    target.translation() = leg.hip + leg.from_hip;
    const Eigen::VectorXd from = *q;
    robot::IkResult r = robot::SolveLinkPose(nao, leg.ankle, target, leg.moved, q);
    if (r.position_error > 1e-3) {
      // Again from a slightly bent leg: from a straight knee the solver may find no way to bend.
      Eigen::VectorXd bent_q = from;
      const double bent[5] = {0.0, -0.2, 0.4, -0.2, 0.0};
      for (std::size_t j = 0; j < leg.moved.size(); ++j) bent_q[leg.moved[j]] = bent[j];
      const robot::IkResult again =
          robot::SolveLinkPose(nao, leg.ankle, target, leg.moved, &bent_q);
      if (again.position_error < r.position_error) {
        r = again;
        *q = bent_q;
      }
    }
    solution.position_error = std::max(solution.position_error, r.position_error);
    solution.rotation_error = std::max(solution.rotation_error, r.rotation_error);
  }
  if (feet.floor_depth > 0) MeasureFloor(nao, feet.R_body_ground, *q, &solution);
  return solution;
}

LegSolution StandLegs(const robot::RobotModel& nao, const robot::CouplingLimits& couplings,
                      const DancerFeet& feet, Eigen::VectorXd* q) {
  constexpr int kAttempts = 6;
  const Eigen::VectorXd start = *q;
  const Eigen::Quaterniond lean(feet.R_body_ground);
  LegSolution solution;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    // Each try a little nearer standing straight over both feet; the last one exactly.
    const double keep = attempt + 1 == kAttempts ? 0.0 : std::pow(0.6, attempt);
    DancerFeet tried = feet;
    tried.left_ankle *= keep;
    tried.right_ankle *= keep;
    tried.R_body_ground = Eigen::Quaterniond::Identity().slerp(keep, lean).toRotationMatrix();
    *q = start;
    solution = SolveLegs(nao, tried, q);
    couplings.Clamp(nao, q);
    nao.ApplyMimic(q);
    MeasureFloor(nao, tried.R_body_ground, *q, &solution);
    solution.attempts = attempt + 1;
    if (solution.level_error <= 0.002 && solution.tilt_error <= 0.03) break;
  }
  return solution;
}

Stance::Stance(double floor, double leg_length, const StanceLimits& limits)
    : floor_(floor), leg_length_(leg_length), limits_(limits) {}

DancerFeet Stance::Place(double t, const Eigen::Vector3d& left_hip,
                         const Eigen::Vector3d& right_hip, const Eigen::Vector3d& left_ankle,
                         const Eigen::Vector3d& right_ankle, const Eigen::Matrix3d& R_GB,
                         const Eigen::Matrix3d& R_GH) {
  const double budget = limits_.slide * leg_length_ * std::max(0.0, t - time_);
  time_ = t;
  const Eigen::Vector3d hips[2] = {left_hip, right_hip}, ankles[2] = {left_ankle, right_ankle};
  Eigen::Vector3d from_hip[2];
  for (int side = 0; side < 2; ++side) {
    const double outward = side == 0 ? 1.0 : -1.0;  // +y is the left leg's outside
    // From the hip along the floor, in the heading frame (ahead, left), within the stance.
    const Eigen::Vector3d d = R_GH.transpose() * (ankles[side] - hips[side]);
    const Eigen::Vector2d target(
        std::clamp(d.x(), -limits_.forward * leg_length_, limits_.forward * leg_length_),
        outward * std::clamp(outward * d.y(), -limits_.inward * leg_length_,
                             limits_.outward * leg_length_));
    // No faster than NAO slides a foot from where it was.
    Eigen::Vector2d move = target - offset_[side];
    if (move.norm() > budget) move *= budget / move.norm();
    offset_[side] += move;
    from_hip[side] = R_GH * Eigen::Vector3d(offset_[side].x(), offset_[side].y(), 0.0);
  }
  DancerFeet feet;
  feet.left_ankle = R_GB.transpose() * from_hip[0];
  feet.right_ankle = R_GB.transpose() * from_hip[1];
  feet.R_body_ground = R_GB.transpose() * R_GH;
  feet.leg_length = leg_length_;
  feet.floor_depth = std::max(0.5 * (left_hip.z() + right_hip.z()) - floor_, 1e-6 * leg_length_);
  feet.min_depth = limits_.crouch;
  feet.max_depth = limits_.stretch;
  return feet;
}

Eigen::Matrix3d LimitTilt(const Eigen::Matrix3d& R_GB, double max_tilt) {
  // R_GB = swing * twist: the twist turns about z, the swing tips z onto the body's up.
  const Eigen::Vector3d up = R_GB.col(2);
  const double tilt = std::acos(std::clamp(up.z(), -1.0, 1.0));
  if (tilt <= max_tilt) return R_GB;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ().cross(up);
  if (axis.norm() < 1e-9) axis = R_GB.col(0).cross(Eigen::Vector3d::UnitZ());
  axis.normalize();
  const Eigen::Matrix3d twist = Eigen::AngleAxisd(-tilt, axis).toRotationMatrix() * R_GB;
  return Eigen::AngleAxisd(max_tilt, axis).toRotationMatrix() * twist;
}

}  // namespace odori::observe
