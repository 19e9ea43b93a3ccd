#include "sim/robot/robot_model.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/check.h"

namespace odori::robot {

RobotModel::RobotModel(std::string name, std::vector<Link> links, std::vector<Joint> joints)
    : name_(std::move(name)), links_(std::move(links)), joints_(std::move(joints)) {
  ODORI_CHECK(!links_.empty());
  ODORI_CHECK(joints_.size() + 1 == links_.size());
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    // Depth-first storage: joint j always carries link j + 1, whose parent came earlier.
    ODORI_CHECK(joints_[j].child_link == static_cast<int>(j) + 1);
    ODORI_CHECK(joints_[j].parent_link >= 0 && joints_[j].parent_link <= static_cast<int>(j));
    if (joints_[j].movable()) {
      joints_[j].q_index = static_cast<int>(position_joints_.size());
      position_joints_.push_back(static_cast<int>(j));
    } else {
      joints_[j].q_index = -1;
    }
  }
  for (const Link& link : links_) total_mass_ += link.inertial.mass;
}

std::optional<int> RobotModel::FindLink(std::string_view name) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

std::optional<int> RobotModel::FindJoint(std::string_view name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

std::optional<int> RobotModel::FindPosition(std::string_view joint_name) const {
  auto j = FindJoint(joint_name);
  if (!j || joints_[*j].q_index < 0) return std::nullopt;
  return joints_[*j].q_index;
}

Eigen::VectorXd RobotModel::ZeroConfiguration() const {
  return Eigen::VectorXd::Zero(num_positions());
}

double RobotModel::EffectivePosition(int joint, const Eigen::VectorXd& q) const {
  const Joint& jt = joints_[joint];
  if (!jt.movable()) return 0.0;
  if (jt.mimic) {
    const Joint& master = joints_[jt.mimic->master];
    return jt.mimic->multiplier * q[master.q_index] + jt.mimic->offset;
  }
  return q[jt.q_index];
}

Result<Eigen::VectorXd> RobotModel::ConfigurationFrom(
    const std::vector<std::pair<std::string, double>>& values, const Eigen::VectorXd& base) const {
  Eigen::VectorXd q = base.size() == 0 ? ZeroConfiguration() : base;
  ODORI_CHECK(q.size() == num_positions());
  std::vector<bool> given(static_cast<std::size_t>(num_positions()), false);
  for (const auto& [name, value] : values) {
    auto index = FindPosition(name);
    if (!index)
      return Fail("joint '" + name + "'",
                  "robot '" + name_ + "' has no movable joint by that name");
    if (given[*index]) return Fail("joint '" + name + "'", "given twice");
    if (!std::isfinite(value)) return Fail("joint '" + name + "'", "value is not a finite number");
    given[*index] = true;
    q[*index] = value;
  }
  ApplyMimic(&q);
  return q;
}

void RobotModel::ApplyMimic(Eigen::VectorXd* q) const {
  ODORI_CHECK(q->size() == num_positions());
  for (const Joint& jt : joints_)
    if (jt.mimic) (*q)[jt.q_index] = EffectivePosition(jt.child_link - 1, *q);
}

void RobotModel::ClampToLimits(Eigen::VectorXd* q) const {
  ODORI_CHECK(q->size() == num_positions());
  for (int i = 0; i < num_positions(); ++i) {
    const Joint& j = joints_[position_joints_[i]];
    if (j.type != JointType::kContinuous && j.lower < j.upper)
      (*q)[i] = std::clamp((*q)[i], j.lower, j.upper);
  }
}

}  // namespace odori::robot
