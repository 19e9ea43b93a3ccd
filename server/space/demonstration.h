#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"
#include "server/space/dance_space.h"
#include "sim/robot/robot_model.h"

namespace odori::space {

/// One recorded pose of a demonstration.
struct DemoPose {
  std::string name;
  double time = 0.0;           ///< seconds from the start
  std::vector<double> values;  ///< robot units (rad; fraction for hands), one per joint column
  std::vector<bool> defined;   ///< false where the file left the joint undriven ("*")
  int line = 0;                ///< line in the source file, 0 if not line-based
};

/// A demonstration by a human dancer, checked against a robot: every joint exists, no joint
/// appears twice, every value is a finite number within the joint's limits and the space's
/// domain (clamped onto them unless read strictly; see `adjustments`), times increase.
struct Demonstration {
  std::string name;
  std::string format;               ///< "odori-json", "webots-motion" or "choregraphe"
  std::string source;               ///< the file it was read from
  std::string content_hash;         ///< FNV-1a 64 of the bytes, 16 hex digits
  std::vector<std::string> joints;  ///< robot joint names, one per value column
  std::vector<DemoPose> poses;
  DemonstrationAdjustments adjustments;  ///< what was clamped or skipped on the way in
};

/// How readers treat what the robot cannot do.
struct ReadOptions {
  /// false: a value past the robot's joint limit or the space's domain is clamped onto it and
  /// reported per joint, and a joint the robot lacks is skipped and reported. true: both are
  /// refused (the file then names the first such value or joint).
  bool strict = false;
};

/// The project's JSON format (docs/FORMATS.md): {"format": "odori-demonstration", "version": 1,
/// "name", "units": "rad" | "deg", "joints": [...], "poses": [{"name", "time", "values": [...]}]}.
/// With "deg", joints the space declares percent are percent. Values may be null (undriven).
/// Error naming the field for malformed input, non-finite values or times that do not increase.
Result<Demonstration> ParseDemonstrationJson(std::string_view text, std::string_view source,
                                             const robot::RobotModel& robot,
                                             const SpaceDefinition& space,
                                             const ReadOptions& options = {});

/// Webots `.motion` (V1.0): "#WEBOTS_MOTION,V1.0,<joints>" then "<[[MM:]SS:]mmm>,<pose>,<values>"
/// rows in radians, "*" for undriven. Webots hand motors LPhalanx1..8 / RPhalanx1..8 read as
/// LHand / RHand (the mean of the phalanges given). Errors name the line and column.
Result<Demonstration> ParseWebotsMotion(std::string_view text, std::string_view source,
                                        const robot::RobotModel& robot,
                                        const SpaceDefinition& space,
                                        const ReadOptions& options = {});

/// Reads the demonstrations a file or folder holds, choosing the format by extension: one from
/// a .json or .motion file; one per motion timeline from a Choregraphe behavior (.xar), a
/// project (.pml) or a project folder (holding one .pml). All or nothing: an Error (naming the
/// file, and line where there is one) if anything cannot be read.
Result<std::vector<Demonstration>> LoadDemonstrations(const std::filesystem::path& path,
                                                      const robot::RobotModel& robot,
                                                      const SpaceDefinition& space,
                                                      const ReadOptions& options = {});

/// FNV-1a 64-bit hash of bytes as 16 hex digits: identifies a demonstration's content.
std::string ContentHash(std::string_view bytes);

/// Parses a Webots time "[[MM:]SS:]mmm" to seconds; false if malformed.
bool ParseMotionTime(std::string_view text, double* seconds);
/// Formats seconds as "MM:SS:mmm" (rounded to the millisecond).
std::string FormatMotionTime(double seconds);

}  // namespace odori::space
