#include "server/space/units.h"

#include <numbers>

namespace odori::space {

double ToRobot(Unit unit, double v) {
  return unit == Unit::kDegree ? v * (std::numbers::pi / 180.0) : v / 100.0;
}

double FromRobot(Unit unit, double v) {
  return unit == Unit::kDegree ? v * (180.0 / std::numbers::pi) : v * 100.0;
}

std::string_view UnitName(Unit unit) { return unit == Unit::kDegree ? "deg" : "percent"; }

std::optional<Unit> ParseUnit(std::string_view name) {
  if (name == "deg") return Unit::kDegree;
  if (name == "percent") return Unit::kPercent;
  return std::nullopt;
}

}  // namespace odori::space
