#pragma once

#include <vector>

#include "common/result.h"
#include "sim/playback/playback.h"
#include "sim/playback/routine_plan.h"

namespace odori::playback {

/// A routine planned (compensated, under limits) and danced in physics.
struct PlayedRoutine {
  RoutinePlan plan;
  PlaybackReport report;
  std::vector<balance::Foot> feet;  ///< the feet played on (BalanceSample's per-foot order)
};

/// The whole path from keyposes to a playback report: finds the feet, plans the trajectory
/// with the compensation asked for, and plays it. Errors name the step that failed.
Result<PlayedRoutine> PlanAndPlay(const robot::RobotModel& model,
                                  std::vector<motion::Keypose> keyposes,
                                  const RoutinePlanOptions& plan_options,
                                  const PlaybackOptions& options);

}  // namespace odori::playback
