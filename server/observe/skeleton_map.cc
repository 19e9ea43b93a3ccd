#include "server/observe/skeleton_map.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "server/observe/skeleton_names.h"
#include "server/observe/skeleton_topology.h"

namespace odori::observe {
namespace {

using Field = std::string SkeletonMap::*;

// Every role's name and field, in Role's order.
constexpr std::array<std::pair<std::string_view, Field>, kRoleCount> kRoles = {{
    {"hips", &SkeletonMap::hips},
    {"neck", &SkeletonMap::neck},
    {"head", &SkeletonMap::head},
    {"left_upper_arm", &SkeletonMap::left_upper_arm},
    {"left_forearm", &SkeletonMap::left_forearm},
    {"left_hand", &SkeletonMap::left_hand},
    {"right_upper_arm", &SkeletonMap::right_upper_arm},
    {"right_forearm", &SkeletonMap::right_forearm},
    {"right_hand", &SkeletonMap::right_hand},
    {"left_thigh", &SkeletonMap::left_thigh},
    {"left_shin", &SkeletonMap::left_shin},
    {"left_foot", &SkeletonMap::left_foot},
    {"right_thigh", &SkeletonMap::right_thigh},
    {"right_shin", &SkeletonMap::right_shin},
    {"right_foot", &SkeletonMap::right_foot},
}};

std::size_t Index(Role r) { return static_cast<std::size_t>(r); }

// "a, b and c".
std::string List(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i)
    out += (i == 0 ? "" : i + 1 == items.size() ? " and " : ", ") + items[i];
  return out;
}

bool Below(const BvhMotion& m, int j, int ancestor) {
  for (; j >= 0; j = m.joints[static_cast<std::size_t>(j)].parent)
    if (j == ancestor) return true;
  return false;
}

// Why roles are still missing: what the closest naming scheme lacks and what topology saw.
Error Missing(const std::vector<Role>& missing, const NamedRoles& named,
              const TopologyRoles& topology) {
  std::vector<std::string> roles, wanted;
  for (Role r : missing) {
    roles.emplace_back(RoleName(r));
    if (!named.wanted[Index(r)].empty()) wanted.push_back(named.wanted[Index(r)]);
  }
  std::string names = "no naming scheme names any joint";
  if (named.count > 0)
    names = "no naming scheme names them (the closest, " + named.scheme + ", names " +
            std::to_string(named.count) + " of 15 roles" +
            (wanted.empty() ? std::string(")") : "; it lacks " + List(wanted) + ")");
  std::string shape = topology.why_not.empty() ? topology.why_no_sides : topology.why_not;
  if (shape.empty()) shape = "its shape puts them on joints other roles already have";
  return Error{"skeleton", "cannot find " + List(roles) + ": " + names +
                               ", and its shape does not show them (" + shape +
                               "); give them in a skeleton map"};
}

}  // namespace

std::string_view RoleName(Role role) { return kRoles[Index(role)].first; }

std::optional<Role> RoleNamed(std::string_view name) {
  for (std::size_t r = 0; r < kRoles.size(); ++r)
    if (kRoles[r].first == name) return static_cast<Role>(r);
  return std::nullopt;
}

std::string RoleSource::Describe() const {
  switch (kind) {
    case Kind::kNamed:
      return "named (" + scheme + ")";
    case Kind::kTopology:
      return "topology";
    case Kind::kYourMap:
      return "your map";
  }
  return "";
}

const std::string& SkeletonMap::joint(Role role) const { return this->*kRoles[Index(role)].second; }
std::string& SkeletonMap::joint(Role role) { return this->*kRoles[Index(role)].second; }

Result<SkeletonMap> MapSkeleton(const BvhMotion& motion,
                                const std::map<std::string, std::string>& table) {
  std::array<int, kRoleCount> joint;
  joint.fill(-1);
  std::array<RoleSource, kRoleCount> found;
  auto used = [&](int j) { return std::find(joint.begin(), joint.end(), j) != joint.end(); };

  // The user's table first: it overrides whatever else would be found.
  for (const auto& [role, name] : table) {
    const std::optional<Role> r = RoleNamed(role);
    if (!r) {
      std::vector<std::string> roles;
      for (const auto& [n, field] : kRoles) roles.emplace_back(n);
      return Error{"skeleton map, " + role, "is not a role (the roles: " + List(roles) + ")"};
    }
    const int j = motion.Find(name);
    if (j < 0) return Error{"skeleton map, " + role, "the capture has no joint '" + name + "'"};
    joint[Index(*r)] = j;
    found[Index(*r)] = {RoleSource::Kind::kYourMap, ""};
  }

  // Then the naming scheme that fits best, for the roles the table left.
  const NamedRoles named = NameRoles(motion);
  for (int r = 0; r < kRoleCount; ++r) {
    const int j = named.joint[static_cast<std::size_t>(r)];
    if (joint[static_cast<std::size_t>(r)] < 0 && j >= 0 && !used(j)) {
      joint[static_cast<std::size_t>(r)] = j;
      found[static_cast<std::size_t>(r)] = {RoleSource::Kind::kNamed, named.scheme};
    }
  }

  // Then the skeleton's shape, its sides anchored on what was named.
  TopologyRoles topology;
  if (used(-1)) {
    topology = RolesFromTopology(motion, joint);
    for (int r = 0; r < kRoleCount; ++r) {
      const int j = topology.joint[static_cast<std::size_t>(r)];
      if (joint[static_cast<std::size_t>(r)] < 0 && j >= 0 && !used(j)) {
        joint[static_cast<std::size_t>(r)] = j;
        found[static_cast<std::size_t>(r)] = {RoleSource::Kind::kTopology, ""};
      }
    }
  }
  std::vector<Role> missing;
  for (int r = 0; r < kRoleCount; ++r)
    if (joint[static_cast<std::size_t>(r)] < 0) missing.push_back(static_cast<Role>(r));
  if (!missing.empty()) return Missing(missing, named, topology);

  // Each chain in order down the skeleton, every role on a joint of its own.
  auto name = [&](Role r) {
    return "'" + motion.joints[static_cast<std::size_t>(joint[Index(r)])].name + "' (" +
           found[Index(r)].Describe() + ")";
  };
  for (int a = 0; a < kRoleCount; ++a)
    for (int b = a + 1; b < kRoleCount; ++b)
      if (joint[static_cast<std::size_t>(a)] == joint[static_cast<std::size_t>(b)])
        return Error{"skeleton", name(static_cast<Role>(a)) + " plays both " +
                                     std::string(RoleName(static_cast<Role>(a))) + " and " +
                                     std::string(RoleName(static_cast<Role>(b)))};
  // Roles are kept by name: a name two joints share would be the first of them to every reader.
  for (int r = 0; r < kRoleCount; ++r) {
    const int j = joint[static_cast<std::size_t>(r)];
    if (motion.Find(motion.joints[static_cast<std::size_t>(j)].name) != j)
      return Error{"skeleton, " + std::string(RoleName(static_cast<Role>(r))),
                   "two joints are named '" + motion.joints[static_cast<std::size_t>(j)].name +
                       "', so it cannot play a role: rename one"};
  }
  const std::pair<Role, Role> chains[] = {
      {Role::kNeck, Role::kHead},
      {Role::kLeftUpperArm, Role::kLeftForearm},
      {Role::kLeftForearm, Role::kLeftHand},
      {Role::kRightUpperArm, Role::kRightForearm},
      {Role::kRightForearm, Role::kRightHand},
      {Role::kLeftThigh, Role::kLeftShin},
      {Role::kLeftShin, Role::kLeftFoot},
      {Role::kRightThigh, Role::kRightShin},
      {Role::kRightShin, Role::kRightFoot},
  };
  for (const auto& [upper, lower] : chains)
    if (!Below(motion, joint[Index(lower)], joint[Index(upper)]))
      return Error{"skeleton, " + std::string(RoleName(lower)),
                   name(lower) + " is not below " + std::string(RoleName(upper)) + " " +
                       name(upper) + " in the skeleton"};

  SkeletonMap map;
  for (int r = 0; r < kRoleCount; ++r)
    map.joint(static_cast<Role>(r)) =
        motion.joints[static_cast<std::size_t>(joint[static_cast<std::size_t>(r)])].name;
  map.found = found;
  map.reference_frame =
      StandingPose(motion, joint[Index(Role::kHips)], joint[Index(Role::kNeck)],
                   {joint[Index(Role::kLeftThigh)], joint[Index(Role::kRightThigh)]},
                   {joint[Index(Role::kLeftFoot)], joint[Index(Role::kRightFoot)]});

  // Up and left must have a direction, or every body frame is undefined.
  const auto poses = ReferencePoses(motion, map);
  auto at = [&](Role r) { return poses[static_cast<std::size_t>(joint[Index(r)])].translation(); };
  const Eigen::Vector3d up = at(Role::kNeck) - at(Role::kHips);
  if (!(up.norm() > 0.0))
    return Error{"skeleton", "the neck " + name(Role::kNeck) + " is where the hips " +
                                 name(Role::kHips) + " are, so up is unknown"};
  const Eigen::Vector3d across = at(Role::kLeftThigh) - at(Role::kRightThigh);
  if (!((across - across.dot(up.normalized()) * up.normalized()).norm() > 1e-9 * up.norm()))
    return Error{"skeleton", "the thighs " + name(Role::kLeftThigh) + " and " +
                                 name(Role::kRightThigh) +
                                 " are not side by side across the spine, so left is unknown"};
  return map;
}

std::vector<Eigen::Isometry3d> ReferencePoses(const BvhMotion& motion, const SkeletonMap& map) {
  if (map.reference_frame < 0 || map.reference_frame >= motion.frames.rows())
    return RestPoses(motion);
  return JointPoses(motion, map.reference_frame);
}

Eigen::Matrix3d BodyFrame(const Eigen::Vector3d& hips, const Eigen::Vector3d& neck,
                          const Eigen::Vector3d& left_thigh, const Eigen::Vector3d& right_thigh) {
  const Eigen::Vector3d up = (neck - hips).normalized();
  Eigen::Vector3d left = left_thigh - right_thigh;
  left = (left - left.dot(up) * up).normalized();
  Eigen::Matrix3d R;
  R.col(0) = left.cross(up);
  R.col(1) = left;
  R.col(2) = up;
  return R;
}

Eigen::Matrix3d GroundFrame(const BvhMotion& motion, const SkeletonMap& map) {
  const int hips = motion.Find(map.hips), neck = motion.Find(map.neck);
  auto at = [](const std::vector<Eigen::Isometry3d>& poses, int joint) {
    return poses[static_cast<std::size_t>(joint)].translation();
  };
  // Up is where the spine points over the whole motion, not in the rest pose alone: a capture
  // may keep its offsets y-up and stand the dancer along z through the root's rotation.
  Eigen::Vector3d z = Eigen::Vector3d::Zero();
  const Eigen::Index frames = motion.frames.rows();
  const Eigen::Index step = std::max<Eigen::Index>(1, frames / 200);
  for (Eigen::Index f = 0; f < frames; f += step) {
    const auto poses = JointPoses(motion, f);
    z += (at(poses, neck) - at(poses, hips)).normalized();
  }
  if (!(z.norm() > 1e-9)) {
    const auto rest = ReferencePoses(motion, map);
    z = at(rest, neck) - at(rest, hips);
  }
  z.normalize();
  // Then the world axis it is nearest: a figure that stands a little crooked stands on level
  // ground.
  Eigen::Index axis = 0;
  z.cwiseAbs().maxCoeff(&axis);
  if (std::abs(z[axis]) >= std::cos(std::numbers::pi / 6)) {
    const double sign = z[axis] > 0 ? 1.0 : -1.0;
    z.setZero();
    z[axis] = sign;
  }
  // Left from the thighs where the motion starts (or in the reference frame, when the rest
  // pose does not stand), level.
  const auto poses = map.reference_frame >= 0 && map.reference_frame < frames
                         ? JointPoses(motion, map.reference_frame)
                     : frames > 0 ? JointPoses(motion, 0)
                                  : RestPoses(motion);
  const Eigen::Matrix3d R_WB =
      BodyFrame(at(poses, hips), at(poses, neck), at(poses, motion.Find(map.left_thigh)),
                at(poses, motion.Find(map.right_thigh)));
  Eigen::Vector3d y = R_WB.col(1) - R_WB.col(1).dot(z) * z;
  if (!(y.norm() > 1e-9)) y = z.cross(R_WB.col(0));  // the thighs in line with up: keep forward
  y.normalize();
  Eigen::Matrix3d R_WG;
  R_WG.col(0) = y.cross(z);
  R_WG.col(1) = y;
  R_WG.col(2) = z;
  return R_WG;
}

}  // namespace odori::observe
