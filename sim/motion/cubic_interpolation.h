#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/result.h"

namespace odori::motion {

/// A point the interpolating function passes: time (s), value and velocity (empty = zero).
struct Knot {
  double t = 0.0;
  Eigen::VectorXd y;
  Eigen::VectorXd v;
};

/// f_n<(t_1, y_1, v_1), ..., (t_n, y_n, v_n)>(t) of the second paper (Eq. 3): one cubic
/// polynomial per pair of neighbouring knots, matching the values and velocities at both ends
/// (cubic Hermite), so the whole curve is C1. Before t_1 and after t_n it holds the end values.
class CubicInterpolation {
 public:
  /// Error if there are fewer than two knots, times do not strictly increase, or the sizes of
  /// values and velocities disagree.
  static Result<CubicInterpolation> Through(std::vector<Knot> knots);

  [[nodiscard]] Eigen::VectorXd Value(double t) const;
  [[nodiscard]] Eigen::VectorXd Velocity(double t) const;
  [[nodiscard]] Eigen::VectorXd Acceleration(double t) const;
  [[nodiscard]] double start() const { return knots_.front().t; }
  [[nodiscard]] double end() const { return knots_.back().t; }

 private:
  explicit CubicInterpolation(std::vector<Knot> knots) : knots_(std::move(knots)) {}
  // Segment index and normalised time in it.
  [[nodiscard]] std::pair<std::size_t, double> Locate(double t) const;
  std::vector<Knot> knots_;
};

/// alpha(t) = -6t^5 + 15t^4 - 10t^3 + 1 (second paper, Eq. 10): 1 at t = 0, 0 at t = 1, with
/// zero first and second derivatives at both ends, so blending with it is C2. t is clamped.
inline double BlendWeight(double t) {
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return ((-6.0 * t + 15.0) * t - 10.0) * t * t * t + 1.0;
}

}  // namespace odori::motion
