#include "sim/motion/joint_trajectory.h"

#include <algorithm>
#include <cmath>

namespace odori::motion {

JointLimits LimitsOf(const robot::RobotModel& model, double acceleration_time,
                     double speed_fraction) {
  const int n = model.num_positions();
  JointLimits l;
  l.lower.resize(n);
  l.upper.resize(n);
  l.velocity.resize(n);
  l.acceleration.resize(n);
  for (int i = 0; i < n; ++i) {
    const robot::Joint& j = model.joints()[model.position_joints()[i]];
    const bool bounded = j.type != robot::JointType::kContinuous && j.lower < j.upper;
    l.lower[i] = bounded ? j.lower : -INFINITY;
    l.upper[i] = bounded ? j.upper : INFINITY;
    l.velocity[i] = j.velocity > 0 ? j.velocity * speed_fraction : INFINITY;
    l.acceleration[i] = l.velocity[i] / acceleration_time;
  }
  return l;
}

void JointTrajectory::Sample(double t, Eigen::VectorXd* position, Eigen::VectorXd* velocity) const {
  const double u = (t - t0) / dt;
  if (samples() == 0) return;
  if (u <= 0 || samples() == 1) {
    *position = q.col(0);
    velocity->setZero(q.rows());
    return;
  }
  const auto k = static_cast<Eigen::Index>(std::floor(u));
  if (k >= samples() - 1) {
    *position = q.col(samples() - 1);
    velocity->setZero(q.rows());
    return;
  }
  const double f = u - static_cast<double>(k);
  *velocity = (q.col(k + 1) - q.col(k)) / dt;
  *position = q.col(k) + f * dt * *velocity;
}

std::vector<Eigen::VectorXd> JointTrajectory::Frames(double fps) const {
  std::vector<Eigen::VectorXd> out;
  const auto count = static_cast<long>(std::floor(duration() * fps + 1e-9)) + 1;
  Eigen::VectorXd q_t, qd_t;
  for (long f = 0; f < count; ++f) {
    Sample(t0 + static_cast<double>(f) / fps, &q_t, &qd_t);
    out.push_back(q_t);
  }
  return out;
}

std::optional<LimitViolation> CheckLimits(const JointTrajectory& trajectory,
                                          const JointLimits& limits, double tolerance) {
  const Eigen::MatrixXd& q = trajectory.q;
  const double dt = trajectory.dt;
  auto exceeds = [&](double value, double limit) {
    return std::abs(value) > limit * (1 + tolerance) + tolerance;
  };
  for (Eigen::Index k = 0; k < q.cols(); ++k) {
    for (Eigen::Index i = 0; i < q.rows(); ++i) {
      const double x = q(i, k);
      if (!(x >= limits.lower[i] - tolerance && x <= limits.upper[i] + tolerance))
        return LimitViolation{static_cast<int>(i), k, "angle", x,
                              x < limits.lower[i] ? limits.lower[i] : limits.upper[i]};
      const double v = k + 1 < q.cols() ? (q(i, k + 1) - x) / dt : 0.0;
      const double v_before = k > 0 ? (x - q(i, k - 1)) / dt : 0.0;
      if (exceeds(v, limits.velocity[i]))
        return LimitViolation{static_cast<int>(i), k, "velocity", v, limits.velocity[i]};
      const double a = (v - v_before) / dt;
      if (exceeds(a, limits.acceleration[i]))
        return LimitViolation{static_cast<int>(i), k, "acceleration", a, limits.acceleration[i]};
    }
  }
  return std::nullopt;
}

}  // namespace odori::motion
