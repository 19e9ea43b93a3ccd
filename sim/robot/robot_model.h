#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"
#include "sim/robot/triangle_mesh.h"

namespace odori::robot {

/// How a joint moves its child link relative to its parent.
enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };

/// A primitive (or mesh) shape attached to a link, in the link frame.
struct Shape {
  enum class Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind = Kind::kBox;
  /// Box: full extents (x, y, z). Cylinder: (radius, length along local z, 0). Sphere: (radius, 0,
  /// 0). Mesh: the URDF's scale along the mesh's own axes.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  /// Mesh only: the file it was read from, and its triangles (shared with every other shape,
  /// link and model using that file). A mesh that could not be found or read is not a shape.
  std::string mesh_path;
  std::shared_ptr<const TriangleMesh> mesh;
  /// Pose of the shape in its link frame.
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
  /// Colour as RGBA in 0..1 and the URDF material name ("left", "right", "body" in odori's NAO);
  /// no name: the URDF gave no material (a mesh then shows its own colours).
  Eigen::Vector4d rgba{0.8, 0.8, 0.8, 1.0};
  std::string material;
};

/// Where the shapes a picture draws for a link come from. A URDF's visuals are drawn when all of
/// them can be; a link whose visual meshes are missing falls back to its collision shapes, and
/// without those to a skeleton: capsules from its frame to its children's joints.
enum class Appearance {
  kNone,        ///< the URDF gives the link no visual (a frame, a sensor): nothing is drawn
  kVisuals,     ///< its visual shapes
  kCollisions,  ///< its collision shapes, standing in for visual meshes that are missing
  kSkeleton,    ///< capsules and spheres in its colour, standing in for both
};

/// Mass properties of a link: mass (kg), centre of mass in the link frame (m) and the rotational
/// inertia about the centre of mass, expressed in the link frame (kg m^2).
struct Inertial {
  double mass = 0.0;
  Eigen::Vector3d p_LCom = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_Com = Eigen::Matrix3d::Zero();
};

/// A rigid body of the tree.
struct Link {
  std::string name;
  int parent_joint = -1;  ///< index into RobotModel::joints(), -1 for the root
  std::vector<int> child_joints;
  Inertial inertial;
  /// The shapes the URDF gives that could be loaded (a missing mesh is counted below instead).
  std::vector<Shape> visuals;
  std::vector<Shape> collisions;
  /// Visual and collision meshes of the URDF that could not be found or read.
  int missing_visual_meshes = 0;
  int missing_collision_meshes = 0;
  /// What pictures draw for this link, in the link frame, and where it comes from.
  Appearance appearance = Appearance::kNone;
  std::vector<Shape> drawn;
};

/// The joint follows another: q_this = multiplier * q_master + offset.
struct Mimic {
  int master = -1;  ///< index into RobotModel::joints()
  double multiplier = 1.0;
  double offset = 0.0;
};

/// A joint between a parent and a child link. Units: radians (metres for prismatic joints);
/// NAO's LHand/RHand are opening fractions 0..1 modelled as revolute joints.
struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  /// Pose of the joint frame in the parent link frame (the child frame at q = 0).
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit axis in the joint frame
  double lower = 0.0;
  double upper = 0.0;
  double velocity = 0.0;  ///< rad/s (no-load maximum for NAO)
  double effort = 0.0;    ///< N m
  std::optional<Mimic> mimic;
  /// Entry of this joint in a configuration vector q, or -1 for fixed joints.
  int q_index = -1;

  [[nodiscard]] bool movable() const { return type != JointType::kFixed; }
};

/// An immutable kinematic tree. Links are stored in depth-first order from the root with the
/// children of each link visited in joint-name order, so parents always precede children and the
/// order is stable whatever the source file's order. Joint i has child link i + 1.
///
/// The configuration vector q has one entry per movable joint, in joint order; entries of mimic
/// joints are ignored by kinematics (their master drives them, see EffectivePosition()).
class RobotModel {
 public:
  RobotModel(std::string name, std::vector<Link> links, std::vector<Joint> joints);

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const std::vector<Link>& links() const { return links_; }
  [[nodiscard]] const std::vector<Joint>& joints() const { return joints_; }
  [[nodiscard]] int num_positions() const { return static_cast<int>(position_joints_.size()); }
  /// Joint index of each q entry.
  [[nodiscard]] const std::vector<int>& position_joints() const { return position_joints_; }
  [[nodiscard]] double total_mass() const { return total_mass_; }

  /// Index of the link / joint with that name, if any.
  [[nodiscard]] std::optional<int> FindLink(std::string_view name) const;
  [[nodiscard]] std::optional<int> FindJoint(std::string_view name) const;
  /// q index of the movable joint with that name, if any.
  [[nodiscard]] std::optional<int> FindPosition(std::string_view joint_name) const;

  /// q with every entry at 0 (NAO: standing straight, arms forward).
  [[nodiscard]] Eigen::VectorXd ZeroConfiguration() const;
  /// The value joint j takes in configuration q, following its mimic master if it has one.
  [[nodiscard]] double EffectivePosition(int joint, const Eigen::VectorXd& q) const;
  /// Copies masters' values into mimic entries, so that q reads as the robot would move.
  void ApplyMimic(Eigen::VectorXd* q) const;
  /// Moves every entry of q into its joint's range (continuous joints and joints without a
  /// range are left alone).
  void ClampToLimits(Eigen::VectorXd* q) const;

  /// A configuration from (joint name, value) pairs in robot units over `base` (the zero
  /// configuration if empty); mimic joints then follow their masters. Error naming the joint
  /// for an unknown or fixed joint, a joint given twice, or a value that is not finite.
  [[nodiscard]] Result<Eigen::VectorXd> ConfigurationFrom(
      const std::vector<std::pair<std::string, double>>& values,
      const Eigen::VectorXd& base = Eigen::VectorXd()) const;

 private:
  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> position_joints_;
  double total_mass_ = 0.0;
};

}  // namespace odori::robot
