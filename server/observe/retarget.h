#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "common/result.h"
#include "server/observe/bvh.h"
#include "sim/robot/coupling_limits.h"
#include "sim/robot/robot_model.h"

namespace odori::observe {

/// Which capture joints play which part. Each bone runs from a joint to the next one down.
struct SkeletonMap {
  std::string hips, neck, head;
  std::string left_upper_arm, left_forearm, left_hand;
  std::string right_upper_arm, right_forearm, right_hand;
  std::string left_thigh, left_shin, left_foot;
  std::string right_thigh, right_shin, right_foot;
};

/// The map for a capture: the user's table (role -> joint name, roles as SkeletonMap's fields)
/// when given, otherwise the first naming scheme whose joints the capture has: CMU/Mixamo
/// (Neck, Head, LeftArm, LeftForeArm, LeftHand, LeftUpLeg, LeftLeg, LeftFoot, with any "prefix:"
/// such as "mixamorig:" ignored) or Poser/MotionBuilder (neck, head, lShldr, lForeArm, lHand,
/// lThigh, lShin, lFoot).
/// Error naming the roles no scheme could fill, or a table entry the capture lacks.
Result<SkeletonMap> MapSkeleton(const BvhMotion& motion,
                                const std::map<std::string, std::string>& table = {});

/// The dancer's body frame, which retargeting takes as NAO's torso frame: z up from the hips to
/// the neck, y left from the right thigh to the left (made square to z), x forward.
Eigen::Matrix3d BodyFrame(const Eigen::Vector3d& hips, const Eigen::Vector3d& neck,
                          const Eigen::Vector3d& left_thigh, const Eigen::Vector3d& right_thigh);

/// How much NAO could not follow: per joint, the frames it spent at a limit and the frames its
/// anti-collision coupling moved it; per bone, the worst angle (rad) between the dancer's bone
/// (the face's direction for the head) and NAO's.
struct RetargetReport {
  std::map<std::string, int> frames_at_limit;
  std::map<std::string, int> frames_coupled;
  std::map<std::string, double> worst_bone_error;
};

/// NAO configurations, one per capture frame, from bone directions (not channel values): the
/// dancer's body frame (hips, spine up to the neck, left from the right thigh to the left) is
/// NAO's torso frame; each arm and leg chain is solved so that NAO's upper arm and forearm (thigh
/// and shin) point where the dancer's do, within NAO's joint limits; the head looks where the
/// dancer's face does (the head joint's frame turning the rest pose's forward direction: yaw,
/// then pitch). Then the couplings (NAO's anti-collision tables: HeadPitch by HeadYaw, AnkleRoll
/// by AnklePitch) clamp what would collide. Wrists, hands and HipYawPitch stay at 0; the ankles
/// keep the feet parallel to the torso.
std::vector<Eigen::VectorXd> Retarget(const BvhMotion& motion, const SkeletonMap& map,
                                      const robot::RobotModel& nao,
                                      const robot::CouplingLimits& couplings,
                                      RetargetReport* report);

}  // namespace odori::observe
