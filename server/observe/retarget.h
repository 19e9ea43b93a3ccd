#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "common/result.h"
#include "server/observe/bvh.h"
#include "server/observe/skeleton_map.h"
#include "sim/robot/coupling_limits.h"
#include "sim/robot/robot_model.h"

namespace odori::observe {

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
/// dancer's face does (the head joint's frame turning the reference pose's forward direction:
/// yaw, then pitch). Then the couplings (NAO's anti-collision tables: HeadPitch by HeadYaw, AnkleRoll
/// by AnklePitch) clamp what would collide. Wrists, hands and HipYawPitch stay at 0; the ankles
/// keep the feet parallel to the torso.
std::vector<Eigen::VectorXd> Retarget(const BvhMotion& motion, const SkeletonMap& map,
                                      const robot::RobotModel& nao,
                                      const robot::CouplingLimits& couplings,
                                      RetargetReport* report);

}  // namespace odori::observe
