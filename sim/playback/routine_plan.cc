#include "sim/playback/routine_plan.h"

namespace odori::playback {

Result<RoutinePlan> PlanRoutine(const balance::LegIk& ik, std::vector<motion::Keypose> keyposes,
                                const RoutinePlanOptions& options) {
  const robot::RobotModel& model = *ik.model();
  ODORI_TRY(motion::ValidateKeyposes(model, keyposes));
  RoutinePlan plan;
  if (options.static_compensation) {
    for (motion::Keypose& kp : keyposes) {
      plan.keyposes.push_back(balance::CompensateStatic(ik, kp.q, options.static_margin));
      kp.q = plan.keyposes.back().q;
    }
  }
  ODORI_ASSIGN_OR_RETURN(planned, motion::PlanTrajectory(model, keyposes, options.trajectory));
  plan.trajectory = std::move(planned.trajectory);
  plan.trajectory_report = std::move(planned.report);
  if (options.dynamic_compensation) {
    plan.zmp = balance::CompensateZmp(ik, &plan.trajectory, options.zmp);
    const motion::JointLimits limits = motion::LimitsOf(model, options.trajectory.acceleration_time,
                                                        options.trajectory.speed_fraction);
    plan.limited_after_zmp = motion::EnforceLimits(limits, &plan.trajectory);
  }
  if (options.dynamic_compensation && plan.limited_after_zmp.empty()) {
    plan.planned_min_zmp_margin = plan.zmp.min_margin_after;
    plan.planned_min_com_margin = plan.zmp.min_com_margin_after;
  } else {
    const balance::PlannedBalance b =
        balance::PlanBalance(ik, plan.trajectory, options.zmp.gravity);
    plan.planned_min_zmp_margin = b.min_zmp_margin();
    plan.planned_min_com_margin = b.min_com_margin();
  }
  return plan;
}

}  // namespace odori::playback
