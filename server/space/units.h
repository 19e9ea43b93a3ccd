#pragma once

#include <optional>
#include <string_view>

namespace odori::space {

/// Unit of a joint's values inside the dance space. The papers' domains and neighbourhoods d_i are
/// degrees; NAO's hands are opening fractions, kept as percent so that a step of 2 d_i means the
/// same kind of change as for an angle.
enum class Unit { kDegree, kPercent };

/// The robot's unit for the same joint: radians for kDegree, a 0..1 fraction for kPercent.
/// This is the one place where dance-space values and robot values are converted.
double ToRobot(Unit unit, double space_value);
double FromRobot(Unit unit, double robot_value);

/// "deg" / "percent".
std::string_view UnitName(Unit unit);
std::optional<Unit> ParseUnit(std::string_view name);

}  // namespace odori::space
