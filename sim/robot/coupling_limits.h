#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"
#include "sim/robot/robot_model.h"

namespace odori::robot {

/// A joint-dependent range: the driven joint's [min, max] is a piecewise-linear function of the
/// driver joint's value (NAO: HeadPitch vs HeadYaw, AnkleRoll vs AnklePitch, to keep the shells
/// from colliding). Held constant beyond the first and last rows. Radians.
struct CouplingLimit {
  std::string driver;
  std::string driven;
  std::vector<double> driver_values;  ///< strictly increasing
  std::vector<double> driven_min;
  std::vector<double> driven_max;

  /// The allowed [min, max] of the driven joint when the driver is at `driver_value`.
  [[nodiscard]] std::pair<double, double> RangeAt(double driver_value) const;
};

/// One violated coupling for a configuration.
struct CouplingViolation {
  std::string driver;
  std::string driven;
  double driver_value = 0.0;
  double driven_value = 0.0;
  double allowed_min = 0.0;
  double allowed_max = 0.0;

  /// e.g. "HeadPitch 0.45 rad outside [-0.67, 0.42] at HeadYaw 0.49 rad".
  [[nodiscard]] std::string ToString() const;
};

/// The set of coupling limits of one robot.
class CouplingLimits {
 public:
  CouplingLimits() = default;
  explicit CouplingLimits(std::vector<CouplingLimit> limits) : limits_(std::move(limits)) {}

  /// Reads an `odori-coupling-limits` JSON file (see data/robots/nao/coupling_limits.json).
  /// Errors name the file and the offending field.
  static Result<CouplingLimits> LoadFile(const std::filesystem::path& path);
  /// Same for JSON text; `source` names it in messages.
  static Result<CouplingLimits> Parse(std::string_view text, const std::string& source);

  /// Checks that every named joint exists in the model; an Error names the first that does not.
  [[nodiscard]] Result<void> Validate(const RobotModel& model) const;

  /// The couplings that q violates (by more than `tolerance` rad). Joints the model lacks are
  /// skipped; call Validate() once to reject such a file.
  [[nodiscard]] std::vector<CouplingViolation> Check(const RobotModel& model,
                                                     const Eigen::VectorXd& q,
                                                     double tolerance = 1e-9) const;

  /// Moves every driven joint of q into its range at its driver's value (the driver is kept:
  /// retargeting favours where the head looks over how far it tilts), in file order. Returns the
  /// couplings that had to move, as they were before.
  std::vector<CouplingViolation> Clamp(const RobotModel& model, Eigen::VectorXd* q) const;

  [[nodiscard]] const std::vector<CouplingLimit>& limits() const { return limits_; }

 private:
  std::vector<CouplingLimit> limits_;
};

}  // namespace odori::robot
