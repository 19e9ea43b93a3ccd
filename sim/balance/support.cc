#include "sim/balance/support.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace odori::balance {
namespace {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Corners of the footprint in the sole frame, z = 0.
std::array<Eigen::Vector3d, 4> SoleCorners(const Foot& f) {
  return {Eigen::Vector3d(f.footprint_min.x(), f.footprint_min.y(), 0),
          Eigen::Vector3d(f.footprint_max.x(), f.footprint_min.y(), 0),
          Eigen::Vector3d(f.footprint_max.x(), f.footprint_max.y(), 0),
          Eigen::Vector3d(f.footprint_min.x(), f.footprint_max.y(), 0)};
}

// The pose with its rotation reduced to the yaw about world z.
Eigen::Isometry3d Flatten(const Eigen::Isometry3d& x) {
  const Eigen::Vector3d ax = x.linear().col(0);
  const double yaw = std::atan2(ax.y(), ax.x());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.translation() = Eigen::Vector3d(x.translation().x(), x.translation().y(), 0.0);
  return out;
}

}  // namespace

Result<std::vector<Foot>> FindFeet(const robot::RobotModel& model,
                                   const std::vector<std::string>& sole_names) {
  std::vector<Foot> feet;
  for (const std::string& name : sole_names) {
    const auto sole = model.FindLink(name);
    if (!sole)
      return Error{"robot " + model.name(),
                   "has no foot sole frame '" + name + "' (a massless link on each sole, z up)"};
    Foot f;
    f.sole_name = name;
    f.sole_link = *sole;
    // The foot is the nearest link up the tree with collision boxes.
    int link = *sole;
    while (link > 0 && model.links()[link].collisions.empty())
      link = model.joints()[model.links()[link].parent_joint].parent_link;
    const robot::Link& foot_link = model.links()[link];
    // Pose of the sole in the foot link: walk the fixed joints between them.
    Eigen::Isometry3d X_FS = Eigen::Isometry3d::Identity();
    for (int l = *sole; l != link; l = model.joints()[model.links()[l].parent_joint].parent_link) {
      const robot::Joint& j = model.joints()[model.links()[l].parent_joint];
      if (j.movable())
        return Error{"robot " + model.name(),
                     "sole frame '" + name + "' is not rigidly attached to a foot link"};
      X_FS = j.X_PJ * X_FS;
    }
    f.foot_link = link;
    f.footprint_min.setConstant(std::numeric_limits<double>::infinity());
    f.footprint_max.setConstant(-std::numeric_limits<double>::infinity());
    bool any_box = false;
    for (const robot::Shape& s : foot_link.collisions) {
      if (s.kind != robot::Shape::Kind::kBox) continue;
      any_box = true;
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner((c & 1 ? 0.5 : -0.5) * s.size.x(),
                                     (c & 2 ? 0.5 : -0.5) * s.size.y(),
                                     (c & 4 ? 0.5 : -0.5) * s.size.z());
        const Eigen::Vector3d p_S = X_FS.inverse() * (s.X_LS * corner);
        f.footprint_min = f.footprint_min.cwiseMin(p_S.head<2>());
        f.footprint_max = f.footprint_max.cwiseMax(p_S.head<2>());
      }
    }
    if (!any_box)
      return Error{"robot " + model.name(), "foot link '" + foot_link.name + "' of sole '" + name +
                                                "' has no collision box"};
    feet.push_back(f);
  }
  if (feet.empty()) return Error{"robot " + model.name(), "no foot sole frames were named"};
  return feet;
}

Polygon ConvexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  Polygon hull(2 * points.size());
  std::size_t k = 0;
  for (const auto& p : points) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

double SignedMargin(const Polygon& polygon, const Eigen::Vector2d& p) {
  if (polygon.empty()) return -std::numeric_limits<double>::infinity();
  if (polygon.size() == 1) return -(polygon[0] - p).norm();
  double distance = std::numeric_limits<double>::infinity();
  bool inside = polygon.size() >= 3;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const auto& a = polygon[i];
    const auto& b = polygon[(i + 1) % polygon.size()];
    distance = std::min(distance, DistanceToSegment(p, a, b));
    if (Cross(a, b, p) < 0) inside = false;
  }
  return inside ? distance : -distance;
}

Eigen::Vector2d ClosestInside(const Polygon& polygon, const Eigen::Vector2d& p, double margin) {
  if (polygon.empty() || SignedMargin(polygon, p) >= margin) return p;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& v : polygon) centroid += v;
  centroid /= static_cast<double>(polygon.size());
  if (polygon.size() < 3 || SignedMargin(polygon, centroid) < margin) return centroid;
  // The shrunk polygon: each edge line moved inward by the margin; its vertices are where
  // neighbouring moved lines meet. Its closest point to an outside p is on one of its edges.
  const std::size_t n = polygon.size();
  std::vector<Eigen::Vector2d> origin(n), dir(n);
  for (std::size_t i = 0; i < n; ++i) {
    dir[i] = (polygon[(i + 1) % n] - polygon[i]).normalized();
    origin[i] = polygon[i] + margin * Eigen::Vector2d(-dir[i].y(), dir[i].x());
  }
  Polygon shrunk;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t prev = (i + n - 1) % n;
    const double denom = dir[prev].x() * dir[i].y() - dir[prev].y() * dir[i].x();
    if (std::abs(denom) < 1e-12) continue;  // collinear neighbours: no vertex between them
    const Eigen::Vector2d d = origin[i] - origin[prev];
    const double t = (d.x() * dir[i].y() - d.y() * dir[i].x()) / denom;
    const Eigen::Vector2d v = origin[prev] + t * dir[prev];
    // A vertex of a moved line pair that lies outside the others means the margin swallowed an
    // edge; the hull of the surviving vertices is then still inside.
    if (SignedMargin(polygon, v) >= margin - 1e-9) shrunk.push_back(v);
  }
  shrunk = ConvexHull(std::move(shrunk));
  if (shrunk.size() < 3) return centroid;
  Eigen::Vector2d best = centroid;
  for (std::size_t i = 0; i < shrunk.size(); ++i) {
    const Eigen::Vector2d& a = shrunk[i];
    const Eigen::Vector2d ab = shrunk[(i + 1) % shrunk.size()] - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector2d candidate = a + t * ab;
    if ((candidate - p).squaredNorm() < (best - p).squaredNorm()) best = candidate;
  }
  return best;
}

std::vector<Eigen::Isometry3d> SolePoses(const std::vector<Foot>& feet,
                                         const robot::KinematicsData& data) {
  std::vector<Eigen::Isometry3d> soles;
  soles.reserve(feet.size());
  for (const Foot& f : feet) soles.push_back(data.X_WL[f.sole_link]);
  return soles;
}

double Penetration(const std::vector<Foot>& feet, const std::vector<Eigen::Isometry3d>& X_RS,
                   int base) {
  // Only heights matter, and they do not depend on where on the ground the base foot is.
  const Eigen::Isometry3d X_BR = X_RS[base].inverse();
  double penetration = 0.0;
  for (int f = 0; f < static_cast<int>(feet.size()); ++f) {
    if (f == base) continue;
    const Eigen::Isometry3d X_BS = X_BR * X_RS[f];
    for (const Eigen::Vector3d& c : SoleCorners(feet[f]))
      penetration = std::max(penetration, -(X_BS * c).z());
  }
  return penetration;
}

Stance StanceOf(const std::vector<Foot>& feet, const std::vector<Eigen::Isometry3d>& X_RS,
                const Eigen::Vector3d& p_RCom, const std::vector<int>& preferred,
                const Eigen::Isometry3d& X_WBase, const StanceTolerance& tolerance) {
  std::vector<int> order = preferred;
  for (int f = 0; f < static_cast<int>(feet.size()); ++f)
    if (std::find(order.begin(), order.end(), f) == order.end()) order.push_back(f);
  int base = order[0];
  double least_penetration = std::numeric_limits<double>::infinity();
  for (int candidate : order) {
    const double penetration = Penetration(feet, X_RS, candidate);
    if (penetration <= tolerance.height) {
      base = candidate;
      break;
    }
    if (penetration < least_penetration) {
      least_penetration = penetration;
      base = candidate;
    }
  }

  Stance stance;
  stance.base_foot = base;
  stance.X_WR = Flatten(X_WBase) * X_RS[base].inverse();
  stance.p_WCom = stance.X_WR * p_RCom;
  std::vector<Eigen::Vector2d> corners;
  for (int f = 0; f < static_cast<int>(feet.size()); ++f) {
    const Eigen::Isometry3d X_WS = stance.X_WR * X_RS[f];
    bool on_ground = f == base;
    if (!on_ground) {
      on_ground = std::acos(std::clamp(X_WS.linear()(2, 2), -1.0, 1.0)) <= tolerance.tilt;
      for (const Eigen::Vector3d& c : SoleCorners(feet[f]))
        on_ground = on_ground && std::abs((X_WS * c).z()) <= tolerance.height;
    }
    if (!on_ground) continue;
    if (f == base) {
      stance.support.insert(stance.support.begin(), f);
    } else {
      stance.support.push_back(f);
    }
    for (const Eigen::Vector3d& c : SoleCorners(feet[f])) corners.push_back((X_WS * c).head<2>());
  }
  stance.polygon = ConvexHull(std::move(corners));
  return stance;
}

Stance PlaceOnGround(const robot::RobotModel& model, const std::vector<Foot>& feet,
                     const Eigen::VectorXd& q, robot::KinematicsData* data,
                     const std::vector<int>& preferred, const Eigen::Isometry3d& X_WBase,
                     const StanceTolerance& tolerance) {
  robot::ForwardKinematics(model, q, data);
  Stance stance =
      StanceOf(feet, SolePoses(feet, *data), data->p_WCom, preferred, X_WBase, tolerance);
  const Eigen::Matrix3d R_WR = stance.X_WR.linear();
  const Eigen::Vector3d p_WR = stance.X_WR.translation();
  for (Eigen::Isometry3d& X : data->X_WL) {
    // Plain 3x3 products: Eigen multiplies them faster than isometry blocks.
    const Eigen::Matrix3d R = X.linear();
    const Eigen::Vector3d p = X.translation();
    X.linear() = R_WR * R;
    X.translation() = p_WR + R_WR * p;
  }
  data->p_WCom = stance.p_WCom;
  return stance;
}

}  // namespace odori::balance
