#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sim/robot/robot_model.h"

namespace odori::robot {

/// A link's colour as its URDF's first visual gives it (material name and RGBA), whether or not
/// that visual's mesh was found: what its stand-ins are drawn in.
struct LinkColour {
  std::string material;
  Eigen::Vector4d rgba{0.8, 0.8, 0.8, 1.0};
};

/// How many links stand in for missing visual meshes, and how.
struct AppearanceCounts {
  int from_collisions = 0;
  int skeleton = 0;
};

/// Chooses what pictures draw for each link (Link::appearance and Link::drawn):
/// - a link with URDF visuals, all of them loaded: those visuals;
/// - one with visual meshes missing: its collision shapes, if it has some and none is missing;
/// - failing those, a skeleton: a capsule from the link's frame to each child joint whose
///   subtree has mass (1 g or more) or shapes, and on a link without such children a sphere at
///   its centre of mass (joined to its frame by a capsule), all in the link's colour. Capsules
///   are 3 % of the robot's size across (its link frames and centres of mass at q = 0), thinner
///   on short segments; a leaf's sphere grows with its share of the robot's mass;
/// - a link without URDF visuals: nothing (kNone).
/// A robot whose URDF gives no visual at all is drawn from its collisions, else as a skeleton,
/// so that every robot has something to draw.
/// Precondition: RobotModel's layout (joint i carries link i + 1, parents first) and one colour
/// a link.
AppearanceCounts ChooseAppearance(const std::vector<Joint>& joints,
                                  const std::vector<LinkColour>& colours, std::vector<Link>* links);

}  // namespace odori::robot
