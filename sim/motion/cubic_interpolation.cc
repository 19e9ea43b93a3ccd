#include "sim/motion/cubic_interpolation.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace odori::motion {

Result<CubicInterpolation> CubicInterpolation::Through(std::vector<Knot> knots) {
  if (knots.size() < 2) return Error{"interpolation", "needs at least two points"};
  const Eigen::Index n = knots[0].y.size();
  for (std::size_t i = 0; i < knots.size(); ++i) {
    Knot& k = knots[i];
    const std::string where = "point " + std::to_string(i);
    if (!std::isfinite(k.t)) return Error{where, "time is not finite"};
    if (i > 0 && !(k.t > knots[i - 1].t))
      return Error{where,
                   "time " + std::to_string(k.t) + " s does not come after the previous one"};
    if (k.y.size() != n) return Error{where, "has a different number of values"};
    if (k.v.size() == 0) k.v = Eigen::VectorXd::Zero(n);
    if (k.v.size() != n) return Error{where, "has a different number of velocities"};
    if (!k.y.allFinite() || !k.v.allFinite()) return Error{where, "has a value that is not finite"};
  }
  return CubicInterpolation(std::move(knots));
}

std::pair<std::size_t, double> CubicInterpolation::Locate(double t) const {
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t,
                                   [](double v, const Knot& k) { return v < k.t; });
  std::size_t i = it == knots_.begin() ? 0 : static_cast<std::size_t>(it - knots_.begin()) - 1;
  i = std::min(i, knots_.size() - 2);
  const double h = knots_[i + 1].t - knots_[i].t;
  return {i, std::clamp((t - knots_[i].t) / h, 0.0, 1.0)};
}

// Hermite basis on s in [0, 1] for values (h00, h01) and velocities scaled by h (h10, h11), and
// their derivatives with respect to s.
Eigen::VectorXd CubicInterpolation::Value(double t) const {
  const auto [i, s] = Locate(t);
  const Knot& a = knots_[i];
  const Knot& b = knots_[i + 1];
  const double h = b.t - a.t;
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * a.y + (s3 - 2 * s2 + s) * h * a.v + (-2 * s3 + 3 * s2) * b.y +
         (s3 - s2) * h * b.v;
}

Eigen::VectorXd CubicInterpolation::Velocity(double t) const {
  if (t <= start() || t >= end()) return Eigen::VectorXd::Zero(knots_[0].y.size());
  const auto [i, s] = Locate(t);
  const Knot& a = knots_[i];
  const Knot& b = knots_[i + 1];
  const double h = b.t - a.t;
  const double s2 = s * s;
  return ((6 * s2 - 6 * s) * a.y + (-6 * s2 + 6 * s) * b.y) / h + (3 * s2 - 4 * s + 1) * a.v +
         (3 * s2 - 2 * s) * b.v;
}

Eigen::VectorXd CubicInterpolation::Acceleration(double t) const {
  if (t < start() || t > end()) return Eigen::VectorXd::Zero(knots_[0].y.size());
  const auto [i, s] = Locate(t);
  const Knot& a = knots_[i];
  const Knot& b = knots_[i + 1];
  const double h = b.t - a.t;
  return ((12 * s - 6) * a.y + (-12 * s + 6) * b.y) / (h * h) +
         ((6 * s - 4) * a.v + (6 * s - 2) * b.v) / h;
}

}  // namespace odori::motion
