#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sim/balance/leg_ik.h"
#include "sim/balance/support.h"
#include "sim/motion/joint_trajectory.h"

namespace odori::balance {

/// How much compensation moved one joint (rad).
struct JointChange {
  std::string joint;
  int q_index = -1;
  double max_change = 0.0;
};

/// (a) Static compensation of one posture.
struct StaticResult {
  Eigen::VectorXd q;           ///< the compensated posture (the input if nothing was needed)
  double margin_before = 0.0;  ///< COM projection to the support polygon's edge (m)
  double margin_after = 0.0;
  bool balanced = false;             ///< margin_after reaches the requested margin
  std::vector<JointChange> changes;  ///< leg joints that moved, largest first
};

/// Moves the leg joints so that the COM projection lies inside the support polygon by
/// `margin`, keeping the legs as close to the posture as it can. The upper body never changes.
StaticResult CompensateStatic(const LegIk& ik, const Eigen::VectorXd& q, double margin);

/// The planned motion's centre of mass and ZMP, sample by sample, standing on the ground.
struct PlannedBalance {
  std::vector<Stance> stances;       ///< per sample (feet that stay down keep their place)
  std::vector<Eigen::Vector2d> zmp;  ///< multibody ZMP of the link COMs (m)
  std::vector<double> zmp_margin;    ///< ZMP to the polygon's edge, positive inside (m)
  [[nodiscard]] double min_zmp_margin() const;
  [[nodiscard]] double min_com_margin() const;
};

/// Places each sample on the ground (the base foot stays where the previous sample left it) and
/// computes the ZMP from the point masses of the links: x_zmp = sum m (x (z'' + g) - z x'') /
/// sum m (z'' + g), accelerations by central differences.
PlannedBalance PlanBalance(const LegIk& ik, const motion::JointTrajectory& trajectory,
                           double gravity = 9.81);

/// (b) Dynamic compensation (second paper, VI-A, after Nishiwaki): the desired ZMP is the planned
/// one moved inside the support polygon by `margin`; the horizontal COM (waist) correction d
/// that realises it under the cart-table model, d - (z_c / g) d'' = desired - planned, is solved
/// along the whole motion, the legs re-solved to carry the COM there with the support feet
/// fixed, and the ZMP recomputed; repeated until the ZMP is inside or `max_iterations`.
struct ZmpOptions {
  double margin = 0.03;  ///< m (tracking errors in physics eat about a centimetre)
  int max_iterations = 8;
  double tolerance = 0.001;  ///< m of ZMP margin short of `margin` accepted
  double gravity = 9.81;
};

struct ZmpResult {
  int iterations = 0;
  bool converged = false;
  double min_margin_before = 0.0;  ///< planned ZMP margin before and after (m)
  double min_margin_after = 0.0;
  double min_com_margin_after = 0.0;  ///< the COM projection's, after
  std::vector<JointChange> changes;
};

ZmpResult CompensateZmp(const LegIk& ik, motion::JointTrajectory* trajectory,
                        const ZmpOptions& options = {});

}  // namespace odori::balance
