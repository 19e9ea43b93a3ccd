#include "renders/scene.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>

#include "common/text.h"

namespace odori::renders {
namespace {

// Side colours: left and right told apart at a glance, the body neutral.
const Eigen::Vector3f kLeft(0.93f, 0.50f, 0.16f);
const Eigen::Vector3f kRight(0.16f, 0.46f, 0.90f);
const Eigen::Vector3f kBody(0.85f, 0.85f, 0.83f);
const Eigen::Vector3f kHighlight(1.0f, 0.84f, 0.10f);
const Eigen::Vector3f kEye(0.10f, 0.11f, 0.14f);

Eigen::Vector3f ColorOf(const robot::Shape& s) {
  if (s.material == "left") return kLeft;
  if (s.material == "right") return kRight;
  if (s.material == "body" || s.material.empty()) return kBody;
  return s.rgba.head<3>().cast<float>();
}

// Exact world bounding box of a mesh: its vertices through X_WS (scale included).
Eigen::AlignedBox3d MeshBounds(const robot::TriangleMesh& mesh, const Eigen::Affine3d& X_WS) {
  const Eigen::Matrix3f R = X_WS.linear().cast<float>();
  const Eigen::Vector3f t = X_WS.translation().cast<float>();
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector3f hi = -lo;
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    const Eigen::Vector3f p = R * mesh.position(i) + t;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo.cast<double>(), hi.cast<double>()};
}

Eigen::Vector3d ShapeScale(const robot::Shape& s) {
  switch (s.kind) {
    case robot::Shape::Kind::kBox:
      return s.size;
    case robot::Shape::Kind::kCylinder:
      return {s.size.x(), s.size.x(), s.size.y()};
    case robot::Shape::Kind::kSphere:
      return Eigen::Vector3d::Constant(s.size.x());
    case robot::Shape::Kind::kMesh:
      break;
  }
  return s.size;
}

// Exact world bounding box of a primitive at pose X_WS (unscaled).
Eigen::AlignedBox3d WorldBounds(const robot::Shape& s, const Eigen::Isometry3d& X_WS) {
  Eigen::AlignedBox3d box;
  const Eigen::Vector3d c = X_WS.translation();
  switch (s.kind) {
    case robot::Shape::Kind::kSphere:
      box.extend(c - Eigen::Vector3d::Constant(s.size.x()));
      box.extend(c + Eigen::Vector3d::Constant(s.size.x()));
      break;
    case robot::Shape::Kind::kCylinder: {
      const Eigen::Vector3d axis = X_WS.linear().col(2);
      const double r = s.size.x(), half = 0.5 * s.size.y();
      const Eigen::Vector3d rim =
          r * (Eigen::Vector3d::Ones() - axis.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
      for (double e : {-half, half}) {
        box.extend(c + e * axis - rim);
        box.extend(c + e * axis + rim);
      }
      break;
    }
    default:
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d corner((k & 1) ? 0.5 : -0.5, (k & 2) ? 0.5 : -0.5,
                                     (k & 4) ? 0.5 : -0.5);
        box.extend(X_WS * corner.cwiseProduct(s.size));
      }
  }
  return box;
}

// The box a link's drawn shapes fill, in the link's own frame.
Eigen::AlignedBox3d LinkBounds(const robot::Link& link) {
  Eigen::AlignedBox3d box;
  for (const robot::Shape& s : link.drawn) {
    if (s.kind != robot::Shape::Kind::kMesh) {
      box.extend(WorldBounds(s, s.X_LS));
    } else if (s.mesh) {
      Eigen::Affine3d X(s.X_LS);
      X.scale(ShapeScale(s));
      box.extend(MeshBounds(*s.mesh, X));
    }
  }
  return box;
}

// Two eyes on the front (+x) of the head, a little above its middle: which way it faces. The
// head is the link named "head" in any case; none when there is no such link or it has no shape.
std::vector<DrawItem> Eyes(const robot::RobotModel& model, const robot::KinematicsData& data) {
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    std::string name = model.links()[l].name;
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (name != "head") continue;
    const Eigen::AlignedBox3d head = LinkBounds(model.links()[l]);
    if (head.isEmpty()) return {};
    const Eigen::Vector3d size = head.sizes();
    const double radius = 0.1 * std::min(size.y(), size.z());
    std::vector<DrawItem> eyes;
    for (double side : {-1.0, 1.0}) {
      const Eigen::Vector3d p_L(head.max().x() - 0.6 * radius,
                                head.center().y() + side * 0.22 * size.y(),
                                head.center().z() + 0.12 * size.z());
      Eigen::Affine3d X(data.X_WL[l] * Eigen::Translation3d(p_L));
      X.scale(radius);
      DrawItem eye;
      eye.kind = robot::Shape::Kind::kSphere;
      eye.X_WS = X.matrix().cast<float>();
      eye.color = kEye;
      eyes.push_back(std::move(eye));
    }
    return eyes;
  }
  return {};
}

}  // namespace

std::string_view ViewName(View view) {
  switch (view) {
    case View::kFront:
      return "front";
    case View::kSide:
      return "side";
    case View::kThreeQuarter:
      return "three-quarter";
    case View::kTop:
      return "top";
  }
  return "front";
}

std::optional<View> ParseView(std::string_view name) {
  for (View v : {View::kFront, View::kSide, View::kThreeQuarter, View::kTop})
    if (ViewName(v) == name) return v;
  return std::nullopt;
}

Camera PresetCamera(View view, const Eigen::AlignedBox3d& bounds, double aspect) {
  Camera c;
  c.target = bounds.center();
  Eigen::Vector3d direction(1.0, 0.0, 0.12);  // from the target towards the camera
  switch (view) {
    case View::kFront:
      direction = Eigen::Vector3d(1.0, 0.0, 0.12);
      break;
    case View::kSide:
      direction = Eigen::Vector3d(0.0, 1.0, 0.12);
      break;
    case View::kThreeQuarter:
      direction = Eigen::Vector3d(0.8, 0.6, 0.45);
      break;
    case View::kTop:
      direction = Eigen::Vector3d(0.0, 0.0, 1.0);
      c.up = Eigen::Vector3d::UnitX();
      break;
  }
  direction.normalize();
  // The camera's own axes: right and up in the picture.
  Eigen::Vector3d right = (-direction).cross(c.up);
  if (right.norm() < 1e-9) right = (-direction).cross(Eigen::Vector3d::UnitX());
  right.normalize();
  const Eigen::Vector3d up = right.cross(-direction);
  // Tangents of the half-angles the box may fill: the picture less the margin on each side.
  const double fill = 1.0 - 2.0 * kFrameMargin;
  const double tan_v = std::tan(0.5 * c.fov_y_deg * std::numbers::pi / 180.0) * fill;
  const double tan_h = tan_v * aspect;
  const std::array<Eigen::Vector3d, 8> corners = [&] {
    std::array<Eigen::Vector3d, 8> out;
    for (int k = 0; k < 8; ++k)
      out[static_cast<std::size_t>(k)] =
          bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k));
    return out;
  }();
  // Back off until every corner of the box is inside the filled part of the picture.
  auto fit = [&] {
    double d = 0.05;
    for (const Eigen::Vector3d& corner : corners) {
      const Eigen::Vector3d o = corner - c.target;
      const double toward = o.dot(direction);
      d = std::max(
          {d, toward + std::abs(o.dot(right)) / tan_h, toward + std::abs(o.dot(up)) / tan_v});
    }
    return d;
  };
  double distance = fit();
  // Aim at the middle of the box's projection and fit again: a few rounds settle it.
  for (int round = 0; round < 3; ++round) {
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (const Eigen::Vector3d& corner : corners) {
      const Eigen::Vector3d o = corner - c.target;
      const double depth = distance - o.dot(direction);
      x0 = std::min(x0, o.dot(right) / depth);
      x1 = std::max(x1, o.dot(right) / depth);
      y0 = std::min(y0, o.dot(up) / depth);
      y1 = std::max(y1, o.dot(up) / depth);
    }
    c.target += distance * (0.5 * (x0 + x1) * right + 0.5 * (y0 + y1) * up);
    distance = fit();
  }
  c.position = c.target + distance * direction;
  return c;
}

namespace {

Eigen::Matrix4d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = (target - eye).normalized();
  Eigen::Vector3d s = f.cross(up);
  if (s.norm() < 1e-9) s = f.cross(Eigen::Vector3d::UnitX());
  s.normalize();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d Perspective(double fov_y_deg, double aspect, double near, double far) {
  const double f = 1.0 / std::tan(0.5 * fov_y_deg * std::numbers::pi / 180.0);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far + near) / (near - far);
  m(2, 3) = 2.0 * far * near / (near - far);
  m(3, 2) = -1.0;
  return m;
}

Eigen::Matrix4d ViewProjectionD(const Camera& camera, double aspect,
                                const Eigen::AlignedBox3d& bounds) {
  const double distance = (camera.position - camera.target).norm();
  const double reach = distance + bounds.diagonal().norm() + 8.0;  // the floor fades out by then
  return Perspective(camera.fov_y_deg, aspect, std::max(0.01, distance * 0.05), reach) *
         LookAt(camera.position, camera.target, camera.up);
}

}  // namespace

Eigen::Matrix4f ViewProjection(const Camera& camera, double aspect,
                               const Eigen::AlignedBox3d& bounds) {
  return ViewProjectionD(camera, aspect, bounds).cast<float>();
}

Eigen::Vector2d ProjectToPixel(const Camera& camera, int width, int height,
                               const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& p_W) {
  const Eigen::Vector4d clip =
      ViewProjectionD(camera, static_cast<double>(width) / height, bounds) * p_W.homogeneous();
  const Eigen::Vector2d ndc = clip.head<2>() / clip.w();
  return {(ndc.x() + 1.0) * 0.5 * width, (1.0 - ndc.y()) * 0.5 * height};
}

Result<Scene> BuildScene(const robot::RobotModel& model, const Eigen::VectorXd& q,
                         const SceneOptions& options) {
  if (q.size() != model.num_positions())
    return Fail("posture", std::to_string(q.size()) + " joint values for a robot with " +
                               std::to_string(model.num_positions()));
  for (int i = 0; i < model.num_positions(); ++i) {
    const robot::Joint& j = model.joints()[model.position_joints()[i]];
    if (j.mimic) continue;
    if (!std::isfinite(q[i])) return Fail("posture, " + j.name, "value is not a finite number");
    if (q[i] < j.lower - 1e-6 || q[i] > j.upper + 1e-6)
      return Fail("posture, " + j.name, FormatNumber(q[i]) + " is outside the joint limits [" +
                                            FormatNumber(j.lower) + ", " + FormatNumber(j.upper) +
                                            "]");
  }
  std::set<int> highlighted_links;
  std::vector<int> marker_joints;
  for (const std::string& name : options.highlight_joints) {
    auto j = model.FindJoint(name);
    if (!j) return Fail("highlight", "robot '" + model.name() + "' has no joint '" + name + "'");
    highlighted_links.insert(model.joints()[*j].child_link);
    marker_joints.push_back(*j);
  }
  // The whole part a changed joint moves: parents precede children in storage.
  for (const robot::Joint& joint : model.joints())
    if (highlighted_links.count(joint.parent_link)) highlighted_links.insert(joint.child_link);

  robot::KinematicsData data(model);
  robot::ForwardKinematics(model, q, &data,
                           options.root_pose.value_or(Eigen::Isometry3d::Identity()));

  Scene scene;
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    for (const robot::Shape& s : model.links()[l].drawn) {
      const bool mesh = s.kind == robot::Shape::Kind::kMesh;
      if (mesh && !s.mesh) continue;
      Eigen::Affine3d X(data.X_WL[l] * s.X_LS);
      X.scale(ShapeScale(s));
      DrawItem item;
      item.kind = s.kind;
      item.X_WS = X.matrix().cast<float>();
      item.highlighted = highlighted_links.count(static_cast<int>(l)) > 0;
      item.color = item.highlighted ? kHighlight : ColorOf(s);
      if (mesh) {
        item.mesh = s.mesh;
        item.mesh_colors = !item.highlighted && s.material.empty();
        scene.bounds.extend(MeshBounds(*s.mesh, X));
      } else {
        scene.bounds.extend(WorldBounds(s, data.X_WL[l] * s.X_LS));
      }
      scene.items.push_back(std::move(item));
    }
  }
  if (scene.items.empty()) return Fail("robot '" + model.name() + "'", "has nothing to draw");
  if (options.face)
    for (DrawItem& eye : Eyes(model, data)) {
      const Eigen::Vector3d c = eye.X_WS.block<3, 1>(0, 3).cast<double>();
      const double r = eye.X_WS.block<3, 1>(0, 0).norm();
      scene.bounds.extend(c - Eigen::Vector3d::Constant(r));
      scene.bounds.extend(c + Eigen::Vector3d::Constant(r));
      scene.items.push_back(std::move(eye));
    }

  // Stand the robot on the floor: its lowest point at z = 0 (a given root pose stays put).
  const double lift = options.root_pose ? 0.0 : -scene.bounds.min().z();
  for (DrawItem& item : scene.items) item.X_WS(2, 3) += static_cast<float>(lift);
  scene.bounds.translate(Eigen::Vector3d(0, 0, lift));
  scene.X_WRoot = options.root_pose.value_or(Eigen::Isometry3d::Identity());
  scene.X_WRoot.translation().z() += lift;
  for (int j : marker_joints) {
    const robot::Joint& joint = model.joints()[j];
    Eigen::Vector3d p = (data.X_WL[joint.parent_link] * joint.X_PJ).translation();
    p.z() += lift;
    scene.markers.push_back(p.cast<float>());
  }
  return scene;
}

}  // namespace odori::renders
