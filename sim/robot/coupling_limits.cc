#include "sim/robot/coupling_limits.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/file_io.h"
#include "common/json_fields.h"

namespace odori::robot {

std::pair<double, double> CouplingLimit::RangeAt(double x) const {
  const auto& xs = driver_values;
  if (x <= xs.front()) return {driven_min.front(), driven_max.front()};
  if (x >= xs.back()) return {driven_min.back(), driven_max.back()};
  const auto hi = static_cast<std::size_t>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin());
  const std::size_t lo = hi - 1;
  const double t = (x - xs[lo]) / (xs[hi] - xs[lo]);
  return {driven_min[lo] + t * (driven_min[hi] - driven_min[lo]),
          driven_max[lo] + t * (driven_max[hi] - driven_max[lo])};
}

std::string CouplingViolation::ToString() const {
  std::ostringstream s;
  s << driven << " " << driven_value << " rad outside [" << allowed_min << ", " << allowed_max
    << "] at " << driver << " " << driver_value << " rad";
  return s.str();
}

Result<CouplingLimits> CouplingLimits::LoadFile(const std::filesystem::path& path) {
  auto text = ReadTextFile(path, "coupling limits file");
  if (!text.ok()) return text.error();
  return Parse(*text, path.string());
}

Result<CouplingLimits> CouplingLimits::Parse(std::string_view text, const std::string& file) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    return Fail(file, std::string("not valid JSON: ") + e.what());
  }
  if (!FieldIs(doc, "format", "odori-coupling-limits"))
    return Fail(file + ": format", "expected \"odori-coupling-limits\"");
  if (!doc.contains("couplings") || !doc["couplings"].is_array())
    return Fail(file + ": couplings", "must be an array");
  std::vector<CouplingLimit> limits;
  for (std::size_t c = 0; c < doc["couplings"].size(); ++c) {
    const auto& item = doc["couplings"][c];
    const std::string where = file + ": couplings[" + std::to_string(c) + "]";
    if (!item.is_object() || !item.contains("driver") || !item["driver"].is_string() ||
        !item.contains("driven") || !item["driven"].is_string())
      return Fail(where, "needs string fields \"driver\" and \"driven\"");
    if (!item.contains("rows") || !item["rows"].is_array() || item["rows"].size() < 2)
      return Fail(where + ".rows", "needs at least two [driver, min, max] rows");
    CouplingLimit limit;
    limit.driver = item["driver"].get<std::string>();
    limit.driven = item["driven"].get<std::string>();
    for (std::size_t r = 0; r < item["rows"].size(); ++r) {
      const auto& row = item["rows"][r];
      const std::string rw = where + ".rows[" + std::to_string(r) + "]";
      if (!row.is_array() || row.size() != 3 || !row[0].is_number() || !row[1].is_number() ||
          !row[2].is_number())
        return Fail(rw, "must be [driver, min, max] numbers");
      const double x = row[0].get<double>(), lo = row[1].get<double>(), hi = row[2].get<double>();
      if (!std::isfinite(x) || !std::isfinite(lo) || !std::isfinite(hi) || lo > hi)
        return Fail(rw, "needs finite values with min <= max");
      if (!limit.driver_values.empty() && x <= limit.driver_values.back())
        return Fail(rw, "driver values must increase strictly");
      limit.driver_values.push_back(x);
      limit.driven_min.push_back(lo);
      limit.driven_max.push_back(hi);
    }
    limits.push_back(std::move(limit));
  }
  return CouplingLimits(std::move(limits));
}

Result<void> CouplingLimits::Validate(const RobotModel& model) const {
  for (const CouplingLimit& l : limits_)
    for (const std::string* name : {&l.driver, &l.driven})
      if (!model.FindPosition(*name))
        return Fail("coupling " + l.driver + "->" + l.driven,
                    "robot '" + model.name() + "' has no movable joint '" + *name + "'");
  return {};
}

std::vector<CouplingViolation> CouplingLimits::Check(const RobotModel& model,
                                                     const Eigen::VectorXd& q,
                                                     double tolerance) const {
  std::vector<CouplingViolation> out;
  for (const CouplingLimit& l : limits_) {
    auto a = model.FindPosition(l.driver);
    auto b = model.FindPosition(l.driven);
    if (!a || !b) continue;
    const double x = q[*a], y = q[*b];
    auto [lo, hi] = l.RangeAt(x);
    if (y < lo - tolerance || y > hi + tolerance) out.push_back({l.driver, l.driven, x, y, lo, hi});
  }
  return out;
}

std::vector<CouplingViolation> CouplingLimits::Clamp(const RobotModel& model,
                                                     Eigen::VectorXd* q) const {
  std::vector<CouplingViolation> moved;
  for (const CouplingLimit& l : limits_) {
    auto a = model.FindPosition(l.driver);
    auto b = model.FindPosition(l.driven);
    if (!a || !b) continue;
    const double x = (*q)[*a], y = (*q)[*b];
    auto [lo, hi] = l.RangeAt(x);
    if (y >= lo && y <= hi) continue;
    moved.push_back({l.driver, l.driven, x, y, lo, hi});
    (*q)[*b] = std::clamp(y, lo, hi);
  }
  return moved;
}

}  // namespace odori::robot
