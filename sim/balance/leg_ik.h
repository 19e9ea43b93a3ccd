#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim/balance/support.h"
#include "sim/robot/kinematics.h"
#include "sim/robot/robot_model.h"

namespace odori::balance {

/// Moves the centre of mass horizontally with the legs alone while the base foot stays where it
/// is and the other support feet keep their poses: a small damped least-squares IK (Eigen) that
/// stays as close as it can to the configuration it started from.
class LegIk {
 public:
  /// The leg joints are the movable, non-mimic joints between the root and each foot.
  LegIk(const robot::RobotModel& model, std::vector<Foot> feet);

  [[nodiscard]] const robot::RobotModel* model() const { return &model_; }
  [[nodiscard]] const std::vector<int>& leg_positions() const { return legs_; }
  [[nodiscard]] const std::vector<Foot>& feet() const { return feet_; }

  struct Options {
    int max_iterations = 50;
    double com_tolerance = 1e-4;   ///< m
    double foot_tolerance = 2e-4;  ///< m (and rad) of support-foot drift allowed
    double damping = 1e-6;         ///< pull towards the starting configuration
  };

  /// Solves for q (in place) whose COM is at com_target (x, y in the world) with the stance's
  /// base foot fixed at its world pose and every other foot where it is in the world (a lifted
  /// foot keeps its place in the dance; the waist moves). Only leg joints change, within their
  /// limits. Returns the remaining COM distance to the target (m).
  double MoveCom(const Stance& stance, const Eigen::Vector2d& com_target, Eigen::VectorXd* q,
                 const Options& options) const;
  double MoveCom(const Stance& stance, const Eigen::Vector2d& com_target,
                 Eigen::VectorXd* q) const {
    return MoveCom(stance, com_target, q, Options{});
  }

 private:
  // Every foot but the base one: held where it is in the world.
  [[nodiscard]] std::vector<int> Held(const Stance& stance) const;
  // Derivatives of the COM (rows 0-1) and of the held feet's poses (6 rows each) with respect
  // to the leg joints, base foot fixed, for link poses already in data.
  void Linearise(const Stance& stance, const robot::KinematicsData& data,
                 Eigen::MatrixXd* jacobian) const;

  const robot::RobotModel& model_;
  std::vector<Foot> feet_;
  std::vector<int> legs_;                      // q indices
  std::vector<std::vector<bool>> in_subtree_;  // [joint][link]: link is below joint
};

}  // namespace odori::balance
