#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "server/observe/bvh.h"
#include "server/observe/skeleton_map.h"

namespace odori::observe {

/// Roles read from the skeleton's shape.
struct TopologyRoles {
  std::array<int, kRoleCount> joint{};  ///< per Role, the joint index, or -1
  std::string why_not;  ///< when nothing was found: what the skeleton lacks, or what is unclear
  /// When the limbs were found but not their sides: why (the roles of both sides stay -1).
  std::string why_no_sides;
};

/// Reads the roles from the tree of joints and its bone lengths (offsets, the same in every
/// pose), and its sides from the directions in a pose that stands (see StandingPose):
///  - the legs and the arms are two pairs of sibling chains whose bones match (within 20%) and
///    each long (a sixth of the longest path through the skeleton or more, so that fingers,
///    toes and small extras are not limbs); the arms branch at or below the legs' branch, which
///    is the hips; the arms' branch keeps a third child, the chain to the head;
///  - along each limb's longest path, bones shorter than a tenth of its longest bone (roll and
///    twist joints, a wrist and a hand at the same place) are merged into the joint before; the
///    last bone half as long as the longest is the forearm (shin), the one before it the upper
///    arm (thigh), the joint at its end the hand (foot);
///  - the neck is where the head's chain starts (the arms' branch when the chain is the head
///    alone), the head its last joint with a bone of a quarter of the chain's length after it;
///  - a chain holding a joint `known` gives a side (left_* or right_*) is on that side, and its
///    pair on the other; otherwise left is up (hips to neck) crossed with forward (the toes'
///    horizontal reach past the ankles, else the face: what hangs off the head sideways of up).
/// `known` holds roles already found elsewhere (-1 for none); they anchor sides only.
TopologyRoles RolesFromTopology(const BvhMotion& motion, const std::array<int, kRoleCount>& known);

/// How far into a capture StandingPose looks: 100,000 frames (over 13 minutes at 120 fps).
inline constexpr Eigen::Index kMostFramesToStand = 100'000;

/// The pose a skeleton's directions are read in: -1 when the rest pose stands, else the first
/// frame (of the first kMostFramesToStand) that does, else -1. A pose stands when both legs
/// (thigh to foot) point within 45 degrees of straight down from the spine (hips to neck).
Eigen::Index StandingPose(const BvhMotion& motion, int hips, int neck,
                          const std::array<int, 2>& thighs, const std::array<int, 2>& feet);

}  // namespace odori::observe
