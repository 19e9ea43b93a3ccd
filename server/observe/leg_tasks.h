#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace odori::observe {

/// The second paper's leg task models (section IV).
enum class LegTaskKind { kStand, kSquat, kLeftStep, kRightStep };

/// "STAND", "SQUAT", "L-STEP" or "R-STEP".
const char* LegTaskName(LegTaskKind kind);

struct LegTask {
  LegTaskKind kind = LegTaskKind::kStand;
  double t0 = 0.0;  ///< s, start
  double t1 = 0.0;  ///< s: SQUAT's lowest waist, STEP's mid-point time when it has one
  double tf = 0.0;  ///< s, end
  /// STEP: the swing foot's displacement from t0 to tf. SQUAT: (0, 0, -depth).
  Eigen::Vector3d stride = Eigen::Vector3d::Zero();
  /// STEP only: the swing foot's position at t1 when its path strays from the plain cubic
  /// between its ends by more than d_step (Eq. 4); the trajectory then goes through it (Eq. 5).
  std::optional<Eigen::Vector3d> mid_point;
};

/// Thresholds, in the input's length unit (metres by default) and seconds.
struct LegTaskOptions {
  double v_step = 0.15;   ///< swing-foot speed of a STEP (Eq. 1)
  double l_step = 0.05;   ///< distance the swing foot travels in a STEP (Eq. 1)
  double l_squat = 0.04;  ///< vertical distance the waist travels, down and up, in a SQUAT (Eq. 2)
  double d_step = 0.02;   ///< deviation that makes a STEP's mid-point valid (Eq. 4)
};

/// Segments the motion into tasks: R-STEPs and L-STEPs first (Eq. 1: the foot faster than v_step
/// throughout and travelling at least l_step), then SQUATs in what is left (Eq. 2: the waist
/// going down then up by at least l_squat), STAND elsewhere. Positions are sampled every dt with
/// z up. The tasks cover the whole motion in time order.
std::vector<LegTask> RecognizeLegTasks(const std::vector<Eigen::Vector3d>& left_foot,
                                       const std::vector<Eigen::Vector3d>& right_foot,
                                       const std::vector<Eigen::Vector3d>& waist, double dt,
                                       const LegTaskOptions& options = {});

/// The swing foot's trajectory a STEP describes: the cubic f_n of Eq. 3 from its start to its
/// end at rest, through the mid-point with its observed velocity when there is one (Eq. 5).
/// Sampled every dt from t0 to tf; start and end are the foot positions there.
std::vector<Eigen::Vector3d> StepTrajectory(const LegTask& step, const Eigen::Vector3d& start,
                                            const Eigen::Vector3d& mid_velocity, double dt);

/// The feet as the task models rebuild them, sampled like the input: each STEP's swing foot on
/// its StepTrajectory (through its mid-point with the velocity observed there), every other foot
/// planted where it was when its task began (a STAND's, a SQUAT's and a STEP's support foot).
struct FootPaths {
  std::vector<Eigen::Vector3d> left, right;
};
FootPaths ModelFootPaths(const std::vector<LegTask>& tasks,
                         const std::vector<Eigen::Vector3d>& left_foot,
                         const std::vector<Eigen::Vector3d>& right_foot, double dt);

}  // namespace odori::observe
