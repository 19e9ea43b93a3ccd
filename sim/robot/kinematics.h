#pragma once

#include <Eigen/Geometry>
#include <string_view>
#include <vector>

#include "sim/robot/robot_model.h"

namespace odori::robot {

/// Scratch state of forward kinematics for one model; one owner, reused across calls.
struct KinematicsData {
  explicit KinematicsData(const RobotModel& model);

  /// Pose of every link in the world frame W, indexed like RobotModel::links().
  std::vector<Eigen::Isometry3d> X_WL;
  /// Whole-body centre of mass in W (m).
  Eigen::Vector3d p_WCom = Eigen::Vector3d::Zero();
};

/// Forward kinematics: fills data->X_WL and data->p_WCom for configuration q (radians; NAO hands
/// as fractions), with the root link at X_WR. Mimic joints follow their masters.
/// Precondition (checked): q.size() == model.num_positions() and data was made for this model.
void ForwardKinematics(const RobotModel& model, const Eigen::VectorXd& q, KinematicsData* data,
                       const Eigen::Isometry3d& X_WR = Eigen::Isometry3d::Identity());

/// Whole-body centre of mass for link poses already in data (as ForwardKinematics leaves them).
Eigen::Vector3d CenterOfMass(const RobotModel& model, const KinematicsData& data);

/// Pose of a named link (frames such as "l_sole" are massless links) after ForwardKinematics.
/// Throws std::invalid_argument for a name the model does not have.
const Eigen::Isometry3d& LinkPose(const RobotModel& model, const KinematicsData& data,
                                  std::string_view link);

}  // namespace odori::robot
