#include "sim/playback/plan_and_play.h"

#include "sim/balance/leg_ik.h"
#include "sim/balance/support.h"

namespace odori::playback {

Result<PlayedRoutine> PlanAndPlay(const robot::RobotModel& model,
                                  std::vector<motion::Keypose> keyposes,
                                  const RoutinePlanOptions& plan_options,
                                  const PlaybackOptions& options) {
  ODORI_ASSIGN_OR_RETURN(feet, balance::FindFeet(model));
  const balance::LegIk ik(model, feet);
  ODORI_ASSIGN_OR_RETURN(plan, PlanRoutine(ik, std::move(keyposes), plan_options));
  ODORI_ASSIGN_OR_RETURN(report, Play(model, feet, plan.trajectory, options));
  return PlayedRoutine{std::move(plan), std::move(report), std::move(feet)};
}

}  // namespace odori::playback
