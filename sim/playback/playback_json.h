#pragma once

#include <string>

#include "sim/playback/dance_fit.h"
#include "sim/playback/playback.h"
#include "sim/playback/routine_plan.h"

namespace odori::playback {

/// Names the report carries besides the figures.
struct ReportContext {
  std::string routine;
  std::string space;
  std::string robot;
};

/// The playback report as JSON (docs/FORMATS.md, "Playback report"): what was played and with
/// which settings, what planning changed (layers, limits, static and ZMP compensation) and what
/// happened (fall, margins, tracking, torques), and with `fit` how the routine fits its music
/// and the ground ("dance_fit"). Margins that do not exist (no contact) are null.
std::string ReportJson(const ReportContext& context, const robot::RobotModel& model,
                       const RoutinePlan& plan, const PlaybackOptions& options,
                       const PlaybackReport& report, const DanceFit* fit = nullptr);

/// A DanceFit as the JSON object of the playback report's "dance_fit" (docs/FORMATS.md), text.
std::string DanceFitJson(const DanceFit& fit);

}  // namespace odori::playback
