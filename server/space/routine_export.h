#pragma once

#include <string>
#include <vector>

#include "common/result.h"
#include "server/space/dance_space.h"

namespace odori::space {

/// A routine for a NAO owner to play on the robot or in Webots.
struct ExportOptions {
  /// Seconds added before the first posture, so the robot first moves from wherever it stands
  /// (NAOqi's angleInterpolation needs times > 0).
  double lead_in = 1.0;
};

/// What an export writes: frames at increasing times (s, before the lead-in), each with the
/// robot-unit value of every space joint (radians; hands 0..1), in the space's joint order.
/// Either a routine's raw keyposes (RoutineKeyframes) or a planned trajectory sampled at a rate
/// (made above this library, where planning lives).
struct SampledMotion {
  std::string name;                         ///< the routine's name
  std::vector<double> times;                ///< s, increasing
  std::vector<std::vector<double>> values;  ///< per frame, one per space joint
  std::vector<std::string> frame_names;     ///< per frame, or empty: "Frame<n>"
  /// Lines said in the file's header where the format has comments (NAOqi, Choregraphe).
  std::vector<std::string> notes;
};

/// A routine's steps as frames: each step's posture at the step's time, named after it.
/// Errors name a missing posture or a routine without steps.
Result<SampledMotion> RoutineKeyframes(const DanceSpace& space, const Routine& routine);

/// Webots `.motion` V1.0: one column per space joint in radians, LHand/RHand written as the
/// eight Webots phalanx motors (LPhalanx1..8 / RPhalanx1..8) with the hand's 0..1 value.
/// The format has no comments: `notes` are not written. Error for a motion without frames or
/// with frames of the wrong size.
Result<std::string> WriteWebotsMotion(const DanceSpace& space, const SampledMotion& motion,
                                      const ExportOptions& options = {});

/// A Python script for NAOqi that wakes the robot and calls
/// ALMotion.angleInterpolation(names, angles, times, True) with every space joint's keys;
/// `notes` open its docstring. Errors as WriteWebotsMotion.
Result<std::string> WriteNaoqiScript(const DanceSpace& space, const SampledMotion& motion,
                                     const ExportOptions& options = {});

/// The routine's raw keyposes as Webots `.motion` (RoutineKeyframes + WriteWebotsMotion).
Result<std::string> ExportWebotsMotion(const DanceSpace& space, const Routine& routine,
                                       const ExportOptions& options = {});

/// The routine's raw keyposes as a NAOqi script (RoutineKeyframes + WriteNaoqiScript).
Result<std::string> ExportNaoqiScript(const DanceSpace& space, const Routine& routine,
                                      const ExportOptions& options = {});

}  // namespace odori::space
