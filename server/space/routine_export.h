#pragma once

#include <string>

#include "common/result.h"
#include "server/space/dance_space.h"

namespace odori::space {

/// A routine for a NAO owner to play on the robot or in Webots.
struct ExportOptions {
  /// Seconds added before the first posture, so the robot first moves from wherever it stands
  /// (NAOqi's angleInterpolation needs times > 0).
  double lead_in = 1.0;
};

/// Webots `.motion` V1.0: one column per space joint in radians, LHand/RHand written as the
/// eight Webots phalanx motors (LPhalanx1..8 / RPhalanx1..8) with the hand's 0..1 value.
/// Errors name a missing posture or a routine without steps.
Result<std::string> ExportWebotsMotion(const DanceSpace& space, const Routine& routine,
                                       const ExportOptions& options = {});

/// A Python script for NAOqi that wakes the robot and calls
/// ALMotion.angleInterpolation(names, angles, times, True) with every space joint's keys.
Result<std::string> ExportNaoqiScript(const DanceSpace& space, const Routine& routine,
                                      const ExportOptions& options = {});

}  // namespace odori::space
