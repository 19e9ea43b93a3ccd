#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"
#include "sim/robot/kinematics.h"
#include "sim/robot/robot_model.h"

namespace odori::renders {

/// Camera presets around a robot that faces +x: front (from +x), side (from the robot's left,
/// +y), three-quarter (front-left, raised), top (from above).
enum class View { kFront, kSide, kThreeQuarter, kTop };

std::string_view ViewName(View view);
std::optional<View> ParseView(std::string_view name);

/// A pinhole camera in world coordinates (metres), z up.
struct Camera {
  Eigen::Vector3d position{1.6, 0.0, 0.45};
  Eigen::Vector3d target{0.0, 0.0, 0.28};
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double fov_y_deg = 30.0;
};

/// Share of the picture's height (or width) left free above and below (or on either side of)
/// the framed box: the box fills the rest in its tighter dimension.
inline constexpr double kFrameMargin = 0.05;

/// A preset camera that frames `bounds` (the robot's world bounding box) for an image of the
/// given aspect ratio (width / height): aimed at the middle of the box's projection, as near as
/// lets every corner of the box fit inside the picture less kFrameMargin on each side. Two
/// pictures framing the same box show the robot at the same scale.
Camera PresetCamera(View view, const Eigen::AlignedBox3d& bounds, double aspect);

/// The GL clip transform (projection * view) of a camera for an image of the given aspect
/// ratio, with near and far planes that enclose `bounds` and the floor around it.
Eigen::Matrix4f ViewProjection(const Camera& camera, double aspect,
                               const Eigen::AlignedBox3d& bounds);

/// Where a world point lands in an image drawn with that camera: (column, row) in pixels, row 0 at
/// the top.
Eigen::Vector2d ProjectToPixel(const Camera& camera, int width, int height,
                               const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& p_W);

/// One shape to draw: a unit box / cylinder / sphere, or a mesh, mapped into the world by `X_WS`
/// (which includes the shape's size or the mesh's scale), with its colour.
struct DrawItem {
  robot::Shape::Kind kind = robot::Shape::Kind::kBox;
  /// kMesh: its triangles, shared with the model (a renderer uploads each mesh once).
  std::shared_ptr<const robot::TriangleMesh> mesh;
  Eigen::Matrix4f X_WS = Eigen::Matrix4f::Identity();
  Eigen::Vector3f color{0.8f, 0.8f, 0.8f};
  /// kMesh: each part in the mesh's own diffuse colour where it has one, `color` elsewhere (the
  /// URDF gave the mesh no material).
  bool mesh_colors = false;
  bool highlighted = false;
};

/// What a renderer draws: the robot's shapes standing on the floor plane z = 0.
struct Scene {
  std::vector<DrawItem> items;
  Eigen::AlignedBox3d bounds;            ///< world bounding box of the items
  std::vector<Eigen::Vector3f> markers;  ///< highlighted joint locations
  /// Pose of the robot's root link in the scene (the lift that puts its lowest point at z = 0).
  Eigen::Isometry3d X_WRoot = Eigen::Isometry3d::Identity();
};

/// Options for turning a configuration into a scene.
struct SceneOptions {
  /// Joints whose moving parts (child link and descendants) are tinted and whose origins get a
  /// marker: what imagination changed.
  std::set<std::string, std::less<>> highlight_joints;
  /// Where the root link is (a simulated state); without it the robot is lowered so that its
  /// lowest point touches the floor.
  std::optional<Eigen::Isometry3d> root_pose;
  /// Eyes on the front of the head (the link named "Head", any case), so that a picture shows
  /// which way the robot faces; a robot without such a link gets none.
  bool face = true;
};

/// Poses the robot at configuration q (radians; hands as fractions), lowers it so that its lowest
/// point touches the floor, and lists what each link's picture is made of (Link::drawn: its
/// visuals, or the stand-ins for visual meshes that are missing), meshes included.
/// Errors: q of the wrong size, non-finite, or outside a joint's limits (naming the joint);
/// a highlight naming a joint the model lacks.
Result<Scene> BuildScene(const robot::RobotModel& model, const Eigen::VectorXd& q,
                         const SceneOptions& options = {});

}  // namespace odori::renders
