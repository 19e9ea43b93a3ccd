#include "sim/robot/link_appearance.h"

#include <algorithm>
#include <cmath>

#include "common/check.h"

namespace odori::robot {
namespace {

// A child subtree lighter than this and without shapes (a sensor or tool frame) gets no capsule.
constexpr double kMattersMass = 1e-3;
// Capsule radius as a share of the robot's size, and at most this share of a segment's length.
constexpr double kRadiusShare = 0.03;
constexpr double kRadiusPerLength = 0.3;
// A leaf's sphere against the capsules, before its share of the mass scales it.
constexpr double kLeafSphere = 1.25;

Shape Coloured(Shape s, const LinkColour& c) {
  s.material = c.material;
  s.rgba = c.rgba;
  return s;
}

Shape Sphere(const Eigen::Vector3d& p_L, double radius, const LinkColour& c) {
  Shape s;
  s.kind = Shape::Kind::kSphere;
  s.size = {radius, 0.0, 0.0};
  s.X_LS.translation() = p_L;
  return Coloured(s, c);
}

// A cylinder from the link frame's origin to p_L (its length along its own z).
Shape Rod(const Eigen::Vector3d& p_L, double radius, const LinkColour& c) {
  Shape s;
  s.kind = Shape::Kind::kCylinder;
  s.size = {radius, p_L.norm(), 0.0};
  s.X_LS.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), p_L).toRotationMatrix();
  s.X_LS.translation() = 0.5 * p_L;
  return Coloured(s, c);
}

struct Skeleton {
  double radius = 0.02;    // capsules (m)
  double mean_mass = 0.0;  // of the links that have mass (kg)
};

// Capsules to the children that matter; a sphere at the centre of mass of a link without any.
std::vector<Shape> SkeletonOf(int l, const std::vector<Joint>& joints,
                              const std::vector<Link>& links, const std::vector<bool>& matters,
                              const Skeleton& skeleton, const LinkColour& colour) {
  const Link& link = links[l];
  std::vector<Shape> out;
  double hub = 0.0;  // the sphere at the link's origin, as wide as its widest capsule
  auto capsule = [&](const Eigen::Vector3d& p_L, double end_radius) {
    const double length = p_L.norm();
    if (length < 1e-6) return;
    const double r = std::min(skeleton.radius, kRadiusPerLength * length);
    out.push_back(Rod(p_L, r, colour));
    out.push_back(Sphere(p_L, std::max(r, end_radius), colour));
    hub = std::max(hub, r);
  };
  bool leaf = true;
  for (int j : link.child_joints) {
    if (!matters[joints[j].child_link]) continue;
    leaf = false;
    capsule(joints[j].X_PJ.translation(), 0.0);
  }
  if (leaf) {
    double scale = 1.0;
    if (skeleton.mean_mass > 0.0)
      scale = std::clamp(std::cbrt(link.inertial.mass / skeleton.mean_mass), 0.35, 1.5);
    const double end = kLeafSphere * skeleton.radius * scale;
    const Eigen::Vector3d p_LCom =
        link.inertial.mass > 0.0 ? link.inertial.p_LCom : Eigen::Vector3d::Zero();
    capsule(p_LCom, end);
    if (out.empty()) out.push_back(Sphere(p_LCom, end, colour));
  }
  if (hub > 0.0) out.push_back(Sphere(Eigen::Vector3d::Zero(), hub, colour));
  return out;
}

}  // namespace

AppearanceCounts ChooseAppearance(const std::vector<Joint>& joints,
                                  const std::vector<LinkColour>& colours,
                                  std::vector<Link>* links_out) {
  std::vector<Link>& links = *links_out;
  ODORI_CHECK(colours.size() == links.size() && joints.size() + 1 == links.size());
  const int n = static_cast<int>(links.size());

  // Which subtrees are worth a capsule: children come after their parents.
  std::vector<bool> matters(n, false);
  bool anything_matters = false;
  for (int l = n - 1; l >= 0; --l) {
    const Link& link = links[l];
    bool m = link.inertial.mass >= kMattersMass || !link.visuals.empty() ||
             !link.collisions.empty() || link.missing_visual_meshes > 0 ||
             link.missing_collision_meshes > 0;
    for (int j : link.child_joints) m = m || matters[joints[j].child_link];
    matters[l] = m;
    anything_matters = anything_matters || m;
  }
  if (!anything_matters) matters.assign(n, true);

  // The robot's size across, from its link frames and centres of mass at q = 0.
  std::vector<Eigen::Isometry3d> X_RL(n, Eigen::Isometry3d::Identity());
  for (const Joint& joint : joints) X_RL[joint.child_link] = X_RL[joint.parent_link] * joint.X_PJ;
  Eigen::AlignedBox3d extent;
  double mass = 0.0;
  int massive = 0;
  for (int l = 0; l < n; ++l) {
    extent.extend(X_RL[l].translation());
    if (links[l].inertial.mass > 0.0) extent.extend(X_RL[l] * links[l].inertial.p_LCom);
    if (links[l].inertial.mass >= kMattersMass) {
      mass += links[l].inertial.mass;
      ++massive;
    }
  }
  Skeleton skeleton;
  const double size = extent.sizes().maxCoeff();
  if (size > 1e-3 && std::isfinite(size)) skeleton.radius = kRadiusShare * size;
  if (massive > 0) skeleton.mean_mass = mass / massive;

  // A URDF without any visual is drawn as if every visual were missing.
  bool any_visual = false;
  for (const Link& link : links)
    any_visual = any_visual || !link.visuals.empty() || link.missing_visual_meshes > 0;

  AppearanceCounts counts;
  for (int l = 0; l < n; ++l) {
    Link& link = links[l];
    link.drawn.clear();
    const bool has_visuals = !link.visuals.empty() || link.missing_visual_meshes > 0;
    if (any_visual && !has_visuals) {
      link.appearance = Appearance::kNone;
    } else if (has_visuals && link.missing_visual_meshes == 0) {
      link.appearance = Appearance::kVisuals;
      link.drawn = link.visuals;
    } else if (!link.collisions.empty() && link.missing_collision_meshes == 0) {
      link.appearance = Appearance::kCollisions;
      for (const Shape& s : link.collisions) link.drawn.push_back(Coloured(s, colours[l]));
      ++counts.from_collisions;
    } else if (!any_visual && !matters[l]) {
      link.appearance = Appearance::kNone;
    } else {
      link.appearance = Appearance::kSkeleton;
      link.drawn = SkeletonOf(l, joints, links, matters, skeleton, colours[l]);
      ++counts.skeleton;
    }
  }
  return counts;
}

}  // namespace odori::robot
