#pragma once

#include <Eigen/Geometry>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"
#include "server/observe/bvh.h"

namespace odori::observe {

/// The parts of a dancer retargeting needs, in the order reports list them. Each bone runs from
/// a role's joint to the next role's down the same chain (upper arm to forearm to hand).
enum class Role {
  kHips,
  kNeck,
  kHead,
  kLeftUpperArm,
  kLeftForearm,
  kLeftHand,
  kRightUpperArm,
  kRightForearm,
  kRightHand,
  kLeftThigh,
  kLeftShin,
  kLeftFoot,
  kRightThigh,
  kRightShin,
  kRightFoot,
};
inline constexpr int kRoleCount = 15;

/// A role's name as skeleton maps and reports spell it: "hips", "left_upper_arm", ...
std::string_view RoleName(Role role);

/// The role called `name`, or nothing.
std::optional<Role> RoleNamed(std::string_view name);

/// How a role's joint was found.
struct RoleSource {
  enum class Kind { kNamed, kTopology, kYourMap };
  Kind kind = Kind::kNamed;
  std::string scheme;  ///< the naming scheme that named it (kNamed only)
  /// "named (<scheme>)", "topology" or "your map".
  [[nodiscard]] std::string Describe() const;
};

/// Which capture joints play which part, how each was found, and the pose the skeleton's
/// directions are read in.
struct SkeletonMap {
  std::string hips, neck, head;
  std::string left_upper_arm, left_forearm, left_hand;
  std::string right_upper_arm, right_forearm, right_hand;
  std::string left_thigh, left_shin, left_foot;
  std::string right_thigh, right_shin, right_foot;
  std::array<RoleSource, kRoleCount> found;  ///< indexed by Role
  /// The pose in which the skeleton's up, forward and left are read: -1 for the rest pose (the
  /// offsets alone), else the first frame whose figure stands, for captures whose rest pose
  /// does not (Rokoko's keep every offset along one axis and pose the figure by channels only).
  Eigen::Index reference_frame = -1;

  /// The joint playing `role`.
  [[nodiscard]] const std::string& joint(Role role) const;
  std::string& joint(Role role);
};

/// The map for a capture. Roles come, in this order of precedence, from
///  1. `table` (role name -> joint name, any subset of the roles: "your map");
///  2. the naming scheme that names most roles ("named"), among: MotionBuilder/Mixamo (also
///     Rokoko's BVH and Perception Neuron's), CMU cgspeed/Biovision, CMU ASF/Acclaim (Vicon's
///     ASF), Xsens MVN, Unity/VRM, Rokoko Studio, OptiTrack Motive, Blender Rigify, Poser/DAZ
///     and 3ds Max Biped/Unreal (see skeleton_names.h for how names compare);
///  3. the skeleton's shape ("topology", see skeleton_topology.h): the legs and arms as two
///     pairs of mirrored chains, the legs branching below the arms, the head the chain left at
///     the arms' branch; thigh, shin and foot (upper arm, forearm and hand) along the last two
///     long bones of each limb, roll joints of (near) zero length merged into the joint before,
///     fingers and toes past the end; left told from right by the sides already found, else by
///     up crossed with forward (the toes, a face, or the knees' bending).
/// Then the reference pose is chosen (SkeletonMap::reference_frame).
/// Errors: a table entry that names no role or a joint the capture lacks; roles still unfound,
/// named with what the closest scheme lacked and what the shape showed; a joint with two roles;
/// a chain out of order (a forearm not below its upper arm, ...); or a reference pose without
/// an up (neck on the hips) or a left (thighs in line with the spine).
Result<SkeletonMap> MapSkeleton(const BvhMotion& motion,
                                const std::map<std::string, std::string>& table = {});

/// World poses of every joint in the map's reference pose (the rest pose or a frame).
std::vector<Eigen::Isometry3d> ReferencePoses(const BvhMotion& motion, const SkeletonMap& map);

/// The dancer's body frame: z up from the hips to the neck, y left from the right thigh to the
/// left (made square to z), x forward.
Eigen::Matrix3d BodyFrame(const Eigen::Vector3d& hips, const Eigen::Vector3d& neck,
                          const Eigen::Vector3d& left_thigh, const Eigen::Vector3d& right_thigh);

/// The capture's ground frame: z up along the dancer's mean hips-to-neck direction over the
/// motion, turned onto the world axis nearest it (within 30 degrees; captures are y- or z-up),
/// y left from the thighs in the first frame (the reference frame when the rest pose does not
/// stand), level; x forward.
Eigen::Matrix3d GroundFrame(const BvhMotion& motion, const SkeletonMap& map);

}  // namespace odori::observe
