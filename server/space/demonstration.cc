#include "server/space/demonstration.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "common/file_io.h"
#include "common/json_fields.h"
#include "common/text.h"
#include "server/space/choregraphe_behavior.h"
#include "server/space/demonstration_limits.h"

namespace odori::space {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> Split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == sep) {
      out.push_back(Trim(s.substr(start, i - start)));
      start = i + 1;
    }
  }
  return out;
}

bool ParseDouble(std::string_view s, double* out) {
  if (s.empty()) return false;
  // from_chars accepts "nan" and "inf"; those are rejected by the finiteness check later,
  // with a message that says so.
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && end == s.data() + s.size();
}

}  // namespace

std::string ContentHash(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

bool ParseMotionTime(std::string_view text, double* seconds) {
  auto parts = Split(text, ':');
  if (parts.empty() || parts.size() > 3) return false;
  long long fields[3] = {0, 0, 0};
  for (std::size_t i = 0; i < parts.size(); ++i) {
    auto& f = fields[3 - parts.size() + i];
    auto [end, ec] = std::from_chars(parts[i].data(), parts[i].data() + parts[i].size(), f);
    if (parts[i].empty() || ec != std::errc() || end != parts[i].data() + parts[i].size() || f < 0)
      return false;
  }
  *seconds = static_cast<double>(fields[0] * 60000 + fields[1] * 1000 + fields[2]) / 1000.0;
  return true;
}

std::string FormatMotionTime(double seconds) {
  const auto ms = static_cast<long long>(std::llround(seconds * 1000.0));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02lld:%02lld:%03lld", ms / 60000, (ms / 1000) % 60, ms % 1000);
  return buf;
}

Result<Demonstration> ParseWebotsMotion(std::string_view text, std::string_view source,
                                        const robot::RobotModel& robot,
                                        const SpaceDefinition& space, const ReadOptions& options) {
  Demonstration d;
  d.format = "webots-motion";
  d.source = std::string(source);
  d.content_hash = ContentHash(text);
  d.name = std::filesystem::path(d.source).stem().string();

  std::vector<std::string_view> lines = Split(text, '\n');
  if (lines.empty() || !lines[0].starts_with("#WEBOTS_MOTION"))
    return Fail(d.source + ":1", "expected a '#WEBOTS_MOTION,V1.0,...' header");
  auto header = Split(lines[0], ',');
  if (header.size() < 2 || header[1] != "V1.0")
    return Fail(d.source + ":1", "unsupported motion version (only V1.0)");

  // Map each header column to a robot joint; Webots phalanges all map to their hand. Columns
  // of joints the robot lacks are skipped (-1).
  std::vector<int> column_of;  // header column (after the first two) -> demonstration column
  std::map<std::string, std::string, std::less<>> driven_by;
  for (std::size_t h = 2; h < header.size(); ++h) {
    std::string token(header[h]);
    std::string joint = token;
    for (const char* side : {"L", "R"})
      if (token.starts_with(std::string(side) + "Phalanx")) joint = std::string(side) + "Hand";
    const std::string where = d.source + ":1, column " + std::to_string(h + 1) + " (" + token + ")";
    if (token.empty()) return Fail(where, "empty joint name");
    ODORI_ASSIGN_OR_RETURN(known,
                           ResolveDemonstrationJoint(robot, joint, where, options, &d.adjustments));
    if (!known) {
      if (!driven_by.try_emplace(token, "").second)
        return Fail(where, "joint '" + token + "' appears twice");
      column_of.push_back(-1);
      continue;
    }
    auto [it, inserted] = driven_by.try_emplace(token, joint);
    if (!inserted) return Fail(where, "joint '" + token + "' appears twice");
    int column = -1;
    for (std::size_t c = 0; c < d.joints.size(); ++c)
      if (d.joints[c] == joint) column = static_cast<int>(c);
    if (column >= 0 && joint == token)
      return Fail(where, "'" + token + "' and a phalanx column both drive " + joint);
    if (column >= 0 && driven_by.count(joint))
      return Fail(where, "'" + token + "' and '" + joint + "' both drive " + joint);
    if (column < 0) {
      column = static_cast<int>(d.joints.size());
      d.joints.push_back(joint);
    }
    column_of.push_back(column);
  }
  if (d.joints.empty())
    return Fail(d.source + ":1", column_of.empty()
                                     ? "header names no joints"
                                     : "header names no joint of robot '" + robot.name() + "'");

  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) break;  // Webots: an empty line ends the data
    const std::string at = d.source + ":" + std::to_string(i + 1);
    auto fields = Split(lines[i], ',');
    if (fields.size() < 2) return Fail(at, "expected '<time>,<pose>,<values...>'");
    DemoPose pose;
    pose.line = static_cast<int>(i + 1);
    pose.name = std::string(fields[1]);
    const std::string where = at + " (" + pose.name + ")";
    if (!ParseMotionTime(fields[0], &pose.time))
      return Fail(where + ", time", "'" + std::string(fields[0]) + "' is not [[MM:]SS:]mmm");
    if (fields.size() - 2 != column_of.size())
      return Fail(where, std::to_string(fields.size() - 2) + " values for " +
                             std::to_string(column_of.size()) + " joints in the header");
    pose.values.assign(d.joints.size(), 0.0);
    pose.defined.assign(d.joints.size(), false);
    std::vector<int> counts(d.joints.size(), 0);
    for (std::size_t f = 2; f < fields.size(); ++f) {
      if (fields[f] == "*" || column_of[f - 2] < 0) continue;
      double v = 0.0;
      if (!ParseDouble(fields[f], &v))
        return Fail(where + ", " + std::string(header[f]),
                    "'" + std::string(fields[f]) + "' is not a number");
      const int c = column_of[f - 2];
      pose.values[c] += v;
      pose.defined[c] = true;
      ++counts[c];
    }
    for (std::size_t c = 0; c < counts.size(); ++c)
      if (counts[c] > 1) pose.values[c] /= counts[c];
    d.poses.push_back(std::move(pose));
  }
  ODORI_TRY(ConformPoses(&d, robot, space, options, [&](std::size_t p) {
    return d.source + ":" + std::to_string(d.poses[p].line) + " (" + d.poses[p].name + ")";
  }));
  return d;
}

Result<Demonstration> ParseDemonstrationJson(std::string_view text, std::string_view source,
                                             const robot::RobotModel& robot,
                                             const SpaceDefinition& space,
                                             const ReadOptions& options) {
  Demonstration d;
  d.format = "odori-json";
  d.source = std::string(source);
  d.content_hash = ContentHash(text);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    return Fail(d.source, std::string("not valid JSON: ") + e.what());
  }
  const std::string& src = d.source;
  if (!FieldIs(doc, "format", "odori-demonstration"))
    return Fail(src + ": format", "expected \"odori-demonstration\"");
  if (!FieldIs(doc, "version", std::int64_t{1}))
    return Fail(src + ": version", "only version 1 is supported");
  if (!doc.contains("name") || !doc["name"].is_string() || doc["name"].get<std::string>().empty())
    return Fail(src + ": name", "must be a non-empty string");
  d.name = doc["name"].get<std::string>();
  ODORI_ASSIGN_OR_RETURN(units, OptionalString(doc, "units", "", src));
  if (units != "rad" && units != "deg") return Fail(src + ": units", "must be \"rad\" or \"deg\"");

  if (!doc.contains("joints") || !doc["joints"].is_array() || doc["joints"].empty())
    return Fail(src + ": joints", "must be a non-empty array of joint names");
  // File column -> demonstration column, -1 for a joint the robot lacks (skipped).
  std::vector<int> column_of;
  std::vector<std::string> named;
  std::vector<Unit> unit_of;
  for (std::size_t c = 0; c < doc["joints"].size(); ++c) {
    const auto& j = doc["joints"][c];
    const std::string where = src + ": joints[" + std::to_string(c) + "]";
    if (!j.is_string()) return Fail(where, "must be a joint name");
    const std::string name = j.get<std::string>();
    for (const std::string& seen : named)
      if (seen == name) return Fail(where, "joint '" + name + "' appears twice");
    named.push_back(name);
    ODORI_ASSIGN_OR_RETURN(known,
                           ResolveDemonstrationJoint(robot, name, where, options, &d.adjustments));
    if (!known) {
      column_of.push_back(-1);
      continue;
    }
    column_of.push_back(static_cast<int>(d.joints.size()));
    d.joints.push_back(name);
    auto k = space.FindJoint(name);
    unit_of.push_back(k ? space.joints[*k].unit : Unit::kDegree);
  }
  if (d.joints.empty())
    return Fail(src + ": joints", "names no joint of robot '" + robot.name() + "'");

  if (!doc.contains("poses") || !doc["poses"].is_array())
    return Fail(src + ": poses", "must be an array");
  for (std::size_t p = 0; p < doc["poses"].size(); ++p) {
    const auto& item = doc["poses"][p];
    std::string where = src + ": poses[" + std::to_string(p) + "]";
    if (!item.is_object()) return Fail(where, "must be an object");
    DemoPose pose;
    ODORI_ASSIGN_OR_RETURN(pose_name,
                           OptionalString(item, "name", "Pose" + std::to_string(p + 1), where));
    pose.name = pose_name;
    where += " (" + pose.name + ")";
    if (!item.contains("time") || !item["time"].is_number())
      return Fail(where + ", time", "must be a number of seconds");
    pose.time = item["time"].get<double>();
    if (!item.contains("values") || !item["values"].is_array())
      return Fail(where + ", values", "must be an array");
    const auto& values = item["values"];
    if (values.size() != column_of.size())
      return Fail(where + ", values", std::to_string(values.size()) + " values for " +
                                          std::to_string(column_of.size()) + " joints");
    pose.values.assign(d.joints.size(), 0.0);
    pose.defined.assign(d.joints.size(), false);
    for (std::size_t f = 0; f < values.size(); ++f) {
      const int c = column_of[f];
      if (values[f].is_null() || c < 0) continue;
      if (!values[f].is_number())
        return Fail(where + ", " + d.joints[c], "value must be a number or null");
      const double v = values[f].get<double>();
      pose.values[c] = units == "rad" ? v : ToRobot(unit_of[c], v);
      pose.defined[c] = true;
    }
    d.poses.push_back(std::move(pose));
  }
  ODORI_TRY(ConformPoses(&d, robot, space, options, [&](std::size_t p) {
    return src + ": poses[" + std::to_string(p) + "] (" + d.poses[p].name + ")";
  }));
  return d;
}

Result<std::vector<Demonstration>> LoadDemonstrations(const std::filesystem::path& path,
                                                      const robot::RobotModel& robot,
                                                      const SpaceDefinition& space,
                                                      const ReadOptions& options) {
  std::error_code ec;
  const std::string ext = LowercaseExtension(path);
  if (std::filesystem::is_directory(path, ec) || ext == "pml")
    return LoadChoregrapheProject(path, robot, space, options);
  auto text = ReadTextFile(path, "demonstration file");
  if (!text.ok()) return text.error();
  if (ext == "xar")
    return ReadChoregrapheBehavior(*text, path.string(), ChoregrapheBehaviorLabel(path), robot,
                                   space, options);
  Result<Demonstration> one =
      Fail(path.string(), "unknown demonstration format '" + path.extension().string() +
                              "' (use .json, .motion, .xar or .pml)");
  if (ext == "motion") one = ParseWebotsMotion(*text, path.string(), robot, space, options);
  if (ext == "json") one = ParseDemonstrationJson(*text, path.string(), robot, space, options);
  if (!one.ok()) return one.error();
  return std::vector<Demonstration>{std::move(*one)};
}

}  // namespace odori::space
