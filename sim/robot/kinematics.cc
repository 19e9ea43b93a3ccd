#include "sim/robot/kinematics.h"

#include <stdexcept>
#include <string>

#include "common/check.h"

namespace odori::robot {

KinematicsData::KinematicsData(const RobotModel& model)
    : X_WL(model.links().size(), Eigen::Isometry3d::Identity()) {}

namespace {

// Pose of the child link in the parent link: the joint frame, then the joint's motion. Works
// on plain 3x3 matrices and vectors, which Eigen multiplies faster than isometry blocks.
void ChildInParent(const Joint& joint, double value, Eigen::Matrix3d* R_PC, Eigen::Vector3d* p_PC) {
  *R_PC = joint.X_PJ.linear();
  *p_PC = joint.X_PJ.translation();
  switch (joint.type) {
    case JointType::kRevolute:
    case JointType::kContinuous:
      *R_PC = *R_PC * Eigen::AngleAxisd(value, joint.axis).toRotationMatrix();
      break;
    case JointType::kPrismatic:
      *p_PC += *R_PC * (value * joint.axis);
      break;
    case JointType::kFixed:
      break;
  }
}

}  // namespace

void ForwardKinematics(const RobotModel& model, const Eigen::VectorXd& q, KinematicsData* data,
                       const Eigen::Isometry3d& X_WR) {
  ODORI_CHECK_MSG(q.size() == model.num_positions(), "q has " + std::to_string(q.size()) +
                                                         " entries, model has " +
                                                         std::to_string(model.num_positions()));
  ODORI_CHECK(data->X_WL.size() == model.links().size());
  data->X_WL[0] = X_WR;
  // Parents precede children in storage, so one forward sweep suffices.
  const auto& joints = model.joints();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    const double value = model.EffectivePosition(static_cast<int>(j), q);
    Eigen::Matrix3d R_PC;
    Eigen::Vector3d p_PC;
    ChildInParent(joint, value, &R_PC, &p_PC);
    const Eigen::Matrix3d R_WP = data->X_WL[joint.parent_link].linear();
    const Eigen::Vector3d p_WP = data->X_WL[joint.parent_link].translation();
    Eigen::Isometry3d& X_WC = data->X_WL[joint.child_link];
    X_WC.linear() = R_WP * R_PC;
    X_WC.translation() = p_WP + R_WP * p_PC;
  }
  data->p_WCom = CenterOfMass(model, *data);
}

Eigen::Vector3d CenterOfMass(const RobotModel& model, const KinematicsData& data) {
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  double mass = 0.0;
  const auto& links = model.links();
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Inertial& in = links[i].inertial;
    weighted += in.mass * (data.X_WL[i] * in.p_LCom);
    mass += in.mass;
  }
  return mass > 0.0 ? Eigen::Vector3d(weighted / mass)
                    : Eigen::Vector3d(data.X_WL[0].translation());
}

const Eigen::Isometry3d& LinkPose(const RobotModel& model, const KinematicsData& data,
                                  std::string_view link) {
  auto index = model.FindLink(link);
  if (!index)
    throw std::invalid_argument("model '" + model.name() + "' has no link '" + std::string(link) +
                                "'");
  return data.X_WL[*index];
}

}  // namespace odori::robot
