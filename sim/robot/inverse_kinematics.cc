#include "sim/robot/inverse_kinematics.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace odori::robot {

std::vector<int> PathFromRoot(const RobotModel& model, int link) {
  std::vector<int> path;
  for (int l = link; l > 0; l = model.joints()[model.links()[l].parent_joint].parent_link)
    path.insert(path.begin(), model.links()[l].parent_joint);
  return path;
}

Eigen::Isometry3d PoseAlongPath(const RobotModel& model, const std::vector<int>& path,
                                const Eigen::VectorXd& q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int j : path) {
    const Joint& joint = model.joints()[j];
    X = X * joint.X_PJ;
    switch (joint.type) {
      case JointType::kRevolute:
      case JointType::kContinuous:
        X.rotate(Eigen::AngleAxisd(model.EffectivePosition(j, q), joint.axis));
        break;
      case JointType::kPrismatic:
        X.translate(model.EffectivePosition(j, q) * joint.axis);
        break;
      case JointType::kFixed:
        break;
    }
  }
  return X;
}

IkResult SolveLinkPose(const RobotModel& model, int link, const Eigen::Isometry3d& X_target,
                       const std::vector<int>& moved, Eigen::VectorXd* q, double rotation_weight) {
  const std::vector<int> path = PathFromRoot(model, link);
  const auto n = static_cast<Eigen::Index>(moved.size());
  auto residual = [&](const Eigen::VectorXd& config) {
    const Eigen::Isometry3d X = PoseAlongPath(model, path, config);
    Eigen::Matrix<double, 6, 1> r;
    r.head<3>() = X.translation() - X_target.translation();
    const Eigen::AngleAxisd error(X_target.linear().transpose() * X.linear());
    r.tail<3>() = rotation_weight * error.angle() * error.axis();
    return r;
  };
  auto limits = [&](int i) {
    const Joint& j = model.joints()[model.position_joints()[i]];
    return std::pair{j.lower, j.upper};
  };
  double damping = 1e-3;
  Eigen::Matrix<double, 6, 1> r = residual(*q);
  for (int it = 0; it < 100 && r.norm() > 1e-10; ++it) {
    Eigen::MatrixXd J(6, n);
    for (Eigen::Index c = 0; c < n; ++c) {
      Eigen::VectorXd plus = *q, minus = *q;
      plus[moved[c]] += 1e-6;
      minus[moved[c]] -= 1e-6;
      J.col(c) = (residual(plus) - residual(minus)) / 2e-6;
    }
    Eigen::MatrixXd normal = J.transpose() * J;
    normal.diagonal().array() += damping;
    const Eigen::VectorXd step = normal.ldlt().solve(-J.transpose() * r);
    Eigen::VectorXd next = *q;
    for (Eigen::Index c = 0; c < n; ++c) {
      const auto [lo, hi] = limits(moved[c]);
      next[moved[c]] = std::clamp(next[moved[c]] + step[c], lo, hi);
    }
    const Eigen::Matrix<double, 6, 1> r_next = residual(next);
    if (r_next.norm() < r.norm()) {  // accept, trust the model more
      const double gain = (next - *q).cwiseAbs().maxCoeff();
      *q = next;
      r = r_next;
      damping = std::max(damping * 0.3, 1e-9);
      if (gain < 1e-9) break;
    } else {  // a step into a limit or past the minimum: smaller steps
      damping *= 10.0;
      if (damping > 1e6) break;
    }
  }
  model.ApplyMimic(q);
  IkResult result;
  result.position_error = r.head<3>().norm();
  result.rotation_error = r.tail<3>().norm() / rotation_weight;
  for (int i : moved) {
    const auto [lo, hi] = limits(i);
    if ((*q)[i] <= lo + 1e-9 || (*q)[i] >= hi - 1e-9) result.at_limit = true;
  }
  return result;
}

}  // namespace odori::robot
