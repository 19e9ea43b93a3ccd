#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "sim/robot/robot_model.h"

namespace odori::motion {

/// Per-joint bounds in model q layout: angle, speed and acceleration.
struct JointLimits {
  Eigen::VectorXd lower, upper, velocity, acceleration;
};

/// The robot's limits: angles and speeds from the URDF; accelerations are speed divided by
/// `acceleration_time` (the URDF has none; NAO's motors reach their no-load speed in about
/// a tenth of a second). `speed_fraction` scales the speeds (the URDF's are no-load maxima).
JointLimits LimitsOf(const robot::RobotModel& model, double acceleration_time = 0.1,
                     double speed_fraction = 1.0);

/// Joint positions on a uniform grid: column k is the configuration at t0 + k dt. The robot
/// starts at rest; velocity k is (q_k+1 - q_k) / dt and holds until the next sample.
struct JointTrajectory {
  double t0 = 0.0;
  double dt = 0.01;
  Eigen::MatrixXd q;  ///< num_positions x samples

  [[nodiscard]] Eigen::Index samples() const { return q.cols(); }
  [[nodiscard]] double duration() const {
    return samples() > 1 ? dt * static_cast<double>(samples() - 1) : 0.0;
  }
  /// Position and velocity at time t (linear between samples, held outside).
  void Sample(double t, Eigen::VectorXd* position, Eigen::VectorXd* velocity) const;
  /// Configurations at `fps` from t0 to the end (for video). Precondition: fps > 0.
  [[nodiscard]] std::vector<Eigen::VectorXd> Frames(double fps) const;
};

/// The first sample that breaks a limit.
struct LimitViolation {
  int q_index = -1;
  Eigen::Index sample = 0;
  std::string what;  ///< "angle", "velocity" or "acceleration"
  double value = 0.0;
  double limit = 0.0;
};

/// Checks every sample's angle, velocity and acceleration (starting from rest) against the
/// limits with a relative tolerance. Mimic joints are checked like the others.
std::optional<LimitViolation> CheckLimits(const JointTrajectory& trajectory,
                                          const JointLimits& limits, double tolerance = 1e-9);

}  // namespace odori::motion
