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

/// A demonstration by a human dancer, validated against a robot: every joint exists, no joint
/// appears twice, every value is a finite number within the joint's limits, times increase.
struct Demonstration {
  std::string name;
  std::string format;  ///< "odori-json" or "webots-motion"
  std::string source;
  std::string content_hash;         ///< FNV-1a 64 of the bytes, 16 hex digits
  std::vector<std::string> joints;  ///< robot joint names, one per value column
  std::vector<DemoPose> poses;
};

/// The project's JSON format (docs/FORMATS.md): {"format": "odori-demonstration", "version": 1,
/// "name", "units": "rad" | "deg", "joints": [...], "poses": [{"name", "time", "values": [...]}]}.
/// With "deg", joints the space declares percent are percent. Values may be null (undriven).
Result<Demonstration> ParseDemonstrationJson(std::string_view text, std::string_view source,
                                             const robot::RobotModel& robot,
                                             const SpaceDefinition& space);

/// Webots `.motion` (V1.0): "#WEBOTS_MOTION,V1.0,<joints>" then "<[[MM:]SS:]mmm>,<pose>,<values>"
/// rows in radians, "*" for undriven. Webots hand motors LPhalanx1..8 / RPhalanx1..8 read as
/// LHand / RHand (the mean of the phalanges given).
Result<Demonstration> ParseWebotsMotion(std::string_view text, std::string_view source,
                                        const robot::RobotModel& robot);

/// Reads a file, choosing the format by extension (.json or .motion).
Result<Demonstration> LoadDemonstration(const std::filesystem::path& path,
                                        const robot::RobotModel& robot,
                                        const SpaceDefinition& space);

/// FNV-1a 64-bit hash of bytes as 16 hex digits: identifies a demonstration's content.
std::string ContentHash(std::string_view bytes);

/// Parses a Webots time "[[MM:]SS:]mmm" to seconds; false if malformed.
bool ParseMotionTime(std::string_view text, double* seconds);
/// Formats seconds as "MM:SS:mmm" (rounded to the millisecond).
std::string FormatMotionTime(double seconds);

}  // namespace odori::space
