#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "common/result.h"
#include "server/space/dance_space.h"
#include "sim/balance/support.h"
#include "sim/robot/robot_model.h"

namespace odori::evolve {

/// What the machine evaluator sees of a posture.
struct PostureFeatures {
  std::vector<double> joints;  ///< every space joint's value scaled to [0, 1] by its domain
  double symmetry = 1.0;       ///< 1 when the left side mirrors the right, lower as they differ
  double novelty = 0.0;  ///< mean over limbs of the distance to the nearest learned element / d_i
  double com_margin = 0.0;  ///< m: COM projection to the support polygon's edge, + inside

  /// The network's input: joints, then symmetry, novelty and COM margin (in cm, for scale).
  [[nodiscard]] Eigen::VectorXd AsVector() const;
};

/// 1 - the mean over left/right joint pairs (LShoulderPitch / RShoulderPitch, ...) of how far
/// the left value is from the mirrored right one, in units of the joint's range; roll and yaw
/// joints mirror with a change of sign. 1 when the space has no pairs.
double Symmetry(const std::vector<space::JointDomain>& joints, const std::vector<double>& values);

/// Features of postures of one space on its robot. Holds references: the space and the model
/// must outlive it.
class FeatureExtractor {
 public:
  /// Error if the robot has no feet to stand on.
  static Result<FeatureExtractor> Create(const space::DanceSpace& space,
                                         const robot::RobotModel& model);
  /// Features of one element per limb (space order). Error naming an element the space lacks.
  Result<PostureFeatures> Of(const std::vector<space::ElementId>& elements) const;
  /// What each entry of `PostureFeatures::AsVector` is: the space's joint names, then
  /// "symmetry", "novelty" and "com_margin_cm".
  [[nodiscard]] std::vector<std::string> Names() const;

 private:
  FeatureExtractor(const space::DanceSpace& space, const robot::RobotModel& model,
                   std::vector<balance::Foot> feet)
      : space_(&space), model_(&model), feet_(std::move(feet)) {}
  const space::DanceSpace* space_;
  const robot::RobotModel* model_;
  std::vector<balance::Foot> feet_;
};

}  // namespace odori::evolve
