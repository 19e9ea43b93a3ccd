#pragma once

#include <vector>

#include "common/result.h"
#include "sim/balance/compensation.h"
#include "sim/balance/leg_ik.h"
#include "sim/motion/trajectory_planner.h"

namespace odori::playback {

/// Everything between a routine's keyposes and the trajectory the robot plays.
struct RoutinePlanOptions {
  motion::TrajectoryOptions trajectory;
  bool static_compensation = true;   ///< (a) each keypose's COM inside its feet
  double static_margin = 0.03;       ///< m
  bool dynamic_compensation = true;  ///< (b) the planned ZMP inside the feet
  balance::ZmpOptions zmp;
};

struct RoutinePlan {
  motion::JointTrajectory trajectory;
  motion::TrajectoryReport trajectory_report;
  std::vector<balance::StaticResult> keyposes;  ///< per keypose, when static compensation ran
  balance::ZmpResult zmp;                       ///< when dynamic compensation ran
  double planned_min_zmp_margin = 0.0;          ///< of the final trajectory (m)
  double planned_min_com_margin = 0.0;
  std::vector<int> limited_after_zmp;  ///< q indices the limit tracker had to follow afterwards
};

/// Keyposes -> static compensation -> trajectory under limits -> ZMP compensation -> limits
/// again. Errors are those of PlanTrajectory (bad keyposes, named).
Result<RoutinePlan> PlanRoutine(const balance::LegIk& ik, std::vector<motion::Keypose> keyposes,
                                const RoutinePlanOptions& options = {});

}  // namespace odori::playback
