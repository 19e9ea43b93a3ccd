#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "common/result.h"
#include "sim/robot/kinematics.h"
#include "sim/robot/robot_model.h"

namespace odori::balance {

/// A foot: its sole frame (a massless link on the sole, z up) and the footprint rectangle of the
/// foot link's collision boxes, in the sole frame.
struct Foot {
  std::string sole_name;
  int sole_link = -1;
  int foot_link = -1;  ///< the link that carries the sole frame and touches the ground
  Eigen::Vector2d footprint_min = Eigen::Vector2d::Zero();
  Eigen::Vector2d footprint_max = Eigen::Vector2d::Zero();
};

/// The robot's feet from its sole frames (NAO: l_sole, r_sole). Error naming what is missing if
/// a sole frame is absent or its foot link has no collision box to stand on.
Result<std::vector<Foot>> FindFeet(const robot::RobotModel& model,
                                   const std::vector<std::string>& sole_names = {"l_sole",
                                                                                 "r_sole"});

/// A convex polygon in the ground plane, counter-clockwise, without repeated points.
using Polygon = std::vector<Eigen::Vector2d>;

/// Convex hull of points (Andrew's monotone chain), counter-clockwise.
Polygon ConvexHull(std::vector<Eigen::Vector2d> points);

/// Distance from p to the polygon's boundary, positive inside and negative outside (-inf for an
/// empty polygon). For fewer than three points the polygon has no inside: the result is minus
/// the distance to the point or segment.
double SignedMargin(const Polygon& polygon, const Eigen::Vector2d& p);

/// The point of the polygon shrunk by `margin` closest to p (p itself when already that deep).
/// Falls back to the polygon's centroid when the shrunk polygon is empty.
Eigen::Vector2d ClosestInside(const Polygon& polygon, const Eigen::Vector2d& p, double margin);

/// How a configuration stands on flat ground: one foot (the base) flat on z = 0, the others in
/// support when they are flat and on the ground too.
struct Stance {
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();  ///< root pose in the world
  int base_foot = 0;                                       ///< index into the feet
  std::vector<int> support;                                ///< feet on the ground, base first
  Polygon polygon;                                         ///< hull of their footprints
  Eigen::Vector3d p_WCom = Eigen::Vector3d::Zero();
  [[nodiscard]] double com_margin() const { return SignedMargin(polygon, p_WCom.head<2>()); }
};

/// Tolerances for deciding which feet touch the ground.
struct StanceTolerance {
  double height = 0.004;  ///< m: a foot this close to the ground is on it
  double tilt = 0.06;     ///< rad: and this close to flat
};

/// Stands configuration q on the ground. The base foot is the first of `preferred` (then the
/// others in order) under which no other foot goes into the ground; its sole is placed at
/// X_WBase (yaw and position kept, tilt removed). data is scratch for forward kinematics.
Stance PlaceOnGround(const robot::RobotModel& model, const std::vector<Foot>& feet,
                     const Eigen::VectorXd& q, robot::KinematicsData* data,
                     const std::vector<int>& preferred = {},
                     const Eigen::Isometry3d& X_WBase = Eigen::Isometry3d::Identity(),
                     const StanceTolerance& tolerance = {});

/// The poses of the feet's sole frames in data (in whatever frame data holds).
std::vector<Eigen::Isometry3d> SolePoses(const std::vector<Foot>& feet,
                                         const robot::KinematicsData& data);

/// How far (m) the other feet would go into the ground if foot `base` stood flat on it, from the
/// soles' poses in the root frame; 0 when they all stay above.
double Penetration(const std::vector<Foot>& feet, const std::vector<Eigen::Isometry3d>& X_RS,
                   int base);

/// The stance (see PlaceOnGround) from the soles' poses and the COM in the root frame only.
Stance StanceOf(const std::vector<Foot>& feet, const std::vector<Eigen::Isometry3d>& X_RS,
                const Eigen::Vector3d& p_RCom, const std::vector<int>& preferred = {},
                const Eigen::Isometry3d& X_WBase = Eigen::Isometry3d::Identity(),
                const StanceTolerance& tolerance = {});

}  // namespace odori::balance
