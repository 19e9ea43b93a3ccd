#include "server/space/demonstration.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "common/file_io.h"
#include "common/json_fields.h"
#include "common/text.h"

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

// Checks every pose of a parsed demonstration against the robot; `where(p)` names pose p.
template <class Where>
Result<void> ValidatePoses(const Demonstration& d, const robot::RobotModel& robot, Where where) {
  if (d.poses.empty()) return Fail(d.source, "demonstration has no poses");
  std::vector<const robot::Joint*> joints;
  for (const std::string& name : d.joints)
    joints.push_back(&robot.joints()[*robot.FindJoint(name)]);
  for (std::size_t p = 0; p < d.poses.size(); ++p) {
    const DemoPose& pose = d.poses[p];
    if (!std::isfinite(pose.time) || pose.time < 0.0)
      return Fail(where(p) + ", time", "must be a finite number >= 0 seconds");
    if (p > 0 && !(pose.time > d.poses[p - 1].time))
      return Fail(where(p) + ", time", "times must increase strictly (" + FormatNumber(pose.time) +
                                           " s after " + FormatNumber(d.poses[p - 1].time) + " s)");
    for (std::size_t c = 0; c < d.joints.size(); ++c) {
      if (!pose.defined[c]) continue;
      const double v = pose.values[c];
      const robot::Joint& j = *joints[c];
      if (!std::isfinite(v)) return Fail(where(p) + ", " + j.name, "value is not a finite number");
      constexpr double kTolerance = 1e-6;  // files round to a few decimals
      if (v < j.lower - kTolerance || v > j.upper + kTolerance)
        return Fail(where(p) + ", " + j.name, FormatNumber(v) + " is outside the joint limits [" +
                                                  FormatNumber(j.lower) + ", " +
                                                  FormatNumber(j.upper) + "]");
    }
  }
  return {};
}

Result<void> CheckJointName(const robot::RobotModel& robot, const std::string& name,
                            const std::string& where) {
  auto j = robot.FindJoint(name);
  if (!j || !robot.joints()[*j].movable())
    return Fail(where, "unknown joint '" + name + "' (robot '" + robot.name() + "')");
  return {};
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
                                        const robot::RobotModel& robot) {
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

  // Map each header column to a robot joint; Webots phalanges all map to their hand.
  std::vector<int> column_of;  // header column (after the first two) -> demonstration column
  std::map<std::string, std::string, std::less<>> driven_by;
  for (std::size_t h = 2; h < header.size(); ++h) {
    std::string token(header[h]);
    std::string joint = token;
    for (const char* side : {"L", "R"})
      if (token.starts_with(std::string(side) + "Phalanx")) joint = std::string(side) + "Hand";
    const std::string where = d.source + ":1, column " + std::to_string(h + 1) + " (" + token + ")";
    if (token.empty()) return Fail(where, "empty joint name");
    ODORI_TRY(CheckJointName(robot, joint, where));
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
  if (d.joints.empty()) return Fail(d.source + ":1", "header names no joints");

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
      if (fields[f] == "*") continue;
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
  ODORI_TRY(ValidatePoses(d, robot, [&](std::size_t p) {
    return d.source + ":" + std::to_string(d.poses[p].line) + " (" + d.poses[p].name + ")";
  }));
  return d;
}

Result<Demonstration> ParseDemonstrationJson(std::string_view text, std::string_view source,
                                             const robot::RobotModel& robot,
                                             const SpaceDefinition& space) {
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
  std::vector<Unit> unit_of;
  for (std::size_t c = 0; c < doc["joints"].size(); ++c) {
    const auto& j = doc["joints"][c];
    const std::string where = src + ": joints[" + std::to_string(c) + "]";
    if (!j.is_string()) return Fail(where, "must be a joint name");
    const std::string name = j.get<std::string>();
    ODORI_TRY(CheckJointName(robot, name, where));
    for (const std::string& seen : d.joints)
      if (seen == name) return Fail(where, "joint '" + name + "' appears twice");
    d.joints.push_back(name);
    auto k = space.FindJoint(name);
    unit_of.push_back(k ? space.joints[*k].unit : Unit::kDegree);
  }

  if (!doc.contains("poses") || !doc["poses"].is_array())
    return Fail(src + ": poses", "must be an array");
  for (std::size_t p = 0; p < doc["poses"].size(); ++p) {
    const auto& item = doc["poses"][p];
    std::string where = src + ": poses[" + std::to_string(p) + "]";
    if (!item.is_object()) return Fail(where, "must be an object");
    DemoPose pose;
    ODORI_ASSIGN_OR_RETURN(pose_name, OptionalString(item, "name", "Pose" + std::to_string(p + 1), where));
    pose.name = pose_name;
    where += " (" + pose.name + ")";
    if (!item.contains("time") || !item["time"].is_number())
      return Fail(where + ", time", "must be a number of seconds");
    pose.time = item["time"].get<double>();
    if (!item.contains("values") || !item["values"].is_array())
      return Fail(where + ", values", "must be an array");
    const auto& values = item["values"];
    if (values.size() != d.joints.size())
      return Fail(where + ", values", std::to_string(values.size()) + " values for " +
                                          std::to_string(d.joints.size()) + " joints");
    pose.values.assign(d.joints.size(), 0.0);
    pose.defined.assign(d.joints.size(), false);
    for (std::size_t c = 0; c < values.size(); ++c) {
      if (values[c].is_null()) continue;
      if (!values[c].is_number())
        return Fail(where + ", " + d.joints[c], "value must be a number or null");
      const double v = values[c].get<double>();
      pose.values[c] = units == "rad" ? v : ToRobot(unit_of[c], v);
      pose.defined[c] = true;
    }
    d.poses.push_back(std::move(pose));
  }
  ODORI_TRY(ValidatePoses(d, robot, [&](std::size_t p) {
    return src + ": poses[" + std::to_string(p) + "] (" + d.poses[p].name + ")";
  }));
  return d;
}

Result<Demonstration> LoadDemonstration(const std::filesystem::path& path,
                                        const robot::RobotModel& robot,
                                        const SpaceDefinition& space) {
  auto text = ReadTextFile(path, "demonstration file");
  if (!text.ok()) return text.error();
  const std::string ext = path.extension().string();
  if (ext == ".motion") return ParseWebotsMotion(*text, path.string(), robot);
  if (ext == ".json") return ParseDemonstrationJson(*text, path.string(), robot, space);
  return Fail(path.string(), "unknown demonstration format '" + ext + "' (use .json or .motion)");
}

}  // namespace odori::space
