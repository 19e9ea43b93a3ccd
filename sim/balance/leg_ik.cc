#include "sim/balance/leg_ik.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>

namespace odori::balance {
namespace {

constexpr double kFootWeight = 10.0;  // support feet matter more than the COM target

Eigen::Vector3d RotationError(const Eigen::Matrix3d& target, const Eigen::Matrix3d& current) {
  const Eigen::AngleAxisd aa(target * current.transpose());
  return aa.angle() * aa.axis();
}

}  // namespace

std::vector<int> LegIk::Held(const Stance& stance) const {
  std::vector<int> held;
  for (int f = 0; f < static_cast<int>(feet_.size()); ++f)
    if (f != stance.base_foot) held.push_back(f);
  return held;
}

LegIk::LegIk(const robot::RobotModel& model, std::vector<Foot> feet)
    : model_(model), feet_(std::move(feet)) {
  const int num_links = static_cast<int>(model.links().size());
  in_subtree_.assign(model.joints().size(), std::vector<bool>(num_links, false));
  for (int l = 0; l < num_links; ++l)
    for (int up = l; up > 0; up = model.joints()[model.links()[up].parent_joint].parent_link)
      in_subtree_[model.links()[up].parent_joint][l] = true;
  for (const Foot& f : feet_) {
    for (int l = f.foot_link; l > 0;
         l = model.joints()[model.links()[l].parent_joint].parent_link) {
      const robot::Joint& j = model.joints()[model.links()[l].parent_joint];
      if (!j.movable()) continue;
      const int driver = j.mimic ? model.joints()[j.mimic->master].q_index : j.q_index;
      if (std::find(legs_.begin(), legs_.end(), driver) == legs_.end()) legs_.push_back(driver);
    }
  }
  std::sort(legs_.begin(), legs_.end());
}

void LegIk::Linearise(const Stance& stance, const robot::KinematicsData& data_in,
                      Eigen::MatrixXd* jacobian) const {
  const robot::KinematicsData* data = &data_in;
  const auto& links = model_.links();
  const int num_links = static_cast<int>(links.size());
  // Mass and mass-weighted COM of every link's subtree, accumulated leaves first.
  std::vector<double> mass(num_links);
  std::vector<Eigen::Vector3d> moment(num_links);
  for (int l = 0; l < num_links; ++l) {
    mass[l] = links[l].inertial.mass;
    moment[l] = mass[l] * (data->X_WL[l] * links[l].inertial.p_LCom);
  }
  for (int l = num_links - 1; l > 0; --l) {
    const int parent = model_.joints()[links[l].parent_joint].parent_link;
    mass[parent] += mass[l];
    moment[parent] += moment[l];
  }
  const double total = mass[0];
  const Eigen::Vector3d total_moment = moment[0];
  const int base_link = feet_[stance.base_foot].foot_link;

  const std::vector<int> held = Held(stance);
  jacobian->setZero(2 + 6 * static_cast<Eigen::Index>(held.size()),
                    static_cast<Eigen::Index>(legs_.size()));
  for (std::size_t c = 0; c < legs_.size(); ++c) {
    const int master = model_.position_joints()[legs_[c]];
    for (int j = 0; j < static_cast<int>(model_.joints().size()); ++j) {
      const robot::Joint& joint = model_.joints()[j];
      double factor = 0.0;
      if (j == master) factor = 1.0;
      if (joint.mimic && joint.mimic->master == master) factor = joint.mimic->multiplier;
      if (factor == 0.0) continue;
      const Eigen::Isometry3d& X_WC = data->X_WL[joint.child_link];
      const Eigen::Vector3d a = factor * (X_WC.linear() * joint.axis);
      const Eigen::Vector3d o = X_WC.translation();
      // With the base foot fixed, a joint above the base foot turns everything that is not
      // below it the other way round.
      const bool base_below = in_subtree_[j][base_link];
      const int child = joint.child_link;
      Eigen::Vector3d dcom;
      if (base_below) {
        const double m = total - mass[child];
        const Eigen::Vector3d rest = (total_moment - moment[child]) / std::max(m, 1e-12);
        dcom = -a.cross(rest - o) * m / total;
      } else {
        const Eigen::Vector3d below = moment[child] / std::max(mass[child], 1e-12);
        dcom = a.cross(below - o) * mass[child] / total;
      }
      jacobian->block<2, 1>(0, static_cast<Eigen::Index>(c)) += dcom.head<2>();
      for (std::size_t s = 0; s < held.size(); ++s) {
        const Foot& f = feet_[held[s]];
        const bool below = in_subtree_[j][f.foot_link];
        double sign = 0.0;
        if (base_below && !below) sign = -1.0;
        if (!base_below && below) sign = 1.0;
        if (sign == 0.0) continue;
        const Eigen::Vector3d p = data->X_WL[f.sole_link].translation();
        const auto row = static_cast<Eigen::Index>(2 + 6 * s);
        jacobian->block<3, 1>(row, static_cast<Eigen::Index>(c)) += sign * a.cross(p - o);
        jacobian->block<3, 1>(row + 3, static_cast<Eigen::Index>(c)) += sign * a;
      }
    }
  }
}

double LegIk::MoveCom(const Stance& stance, const Eigen::Vector2d& com_target, Eigen::VectorXd* q,
                      const Options& options) const {
  robot::KinematicsData data(model_);
  robot::ForwardKinematics(model_, *q, &data, stance.X_WR);
  // What stays put: the base sole, and every other support foot's sole.
  const Eigen::Isometry3d X_WBase = data.X_WL[feet_[stance.base_foot].sole_link];
  const std::vector<int> held = Held(stance);
  std::vector<Eigen::Isometry3d> hold;
  for (int f : held) hold.push_back(data.X_WL[feet_[f].sole_link]);
  const Eigen::VectorXd start = *q;
  const auto n = static_cast<Eigen::Index>(legs_.size());

  Eigen::MatrixXd jacobian;
  Eigen::VectorXd error;
  double com_error = 0.0;
  for (int it = 0; it <= options.max_iterations; ++it) {
    // Re-root: the base sole where it was.
    robot::ForwardKinematics(model_, *q, &data);
    const Eigen::Isometry3d X_WR =
        X_WBase * (data.X_WL[feet_[stance.base_foot].sole_link].inverse());
    for (auto& X : data.X_WL) X = X_WR * X;
    data.p_WCom = X_WR * data.p_WCom;

    error.setZero(2 + 6 * static_cast<Eigen::Index>(hold.size()));
    error.head<2>() = com_target - data.p_WCom.head<2>();
    double foot_error = 0.0;
    for (std::size_t s = 0; s < hold.size(); ++s) {
      const Eigen::Isometry3d& now = data.X_WL[feet_[held[s]].sole_link];
      const auto row = static_cast<Eigen::Index>(2 + 6 * s);
      error.segment<3>(row) = hold[s].translation() - now.translation();
      error.segment<3>(row + 3) = RotationError(hold[s].linear(), now.linear());
      foot_error = std::max(foot_error, error.segment<6>(row).cwiseAbs().maxCoeff());
    }
    com_error = error.head<2>().norm();
    if ((com_error <= options.com_tolerance && foot_error <= options.foot_tolerance) ||
        it == options.max_iterations)
      break;
    Linearise(stance, data, &jacobian);
    Eigen::VectorXd w = Eigen::VectorXd::Constant(error.size(), kFootWeight);
    w.head<2>().setOnes();
    Eigen::MatrixXd normal = jacobian.transpose() * w.asDiagonal() * jacobian;
    Eigen::VectorXd rhs = jacobian.transpose() * w.asDiagonal() * error;
    for (Eigen::Index c = 0; c < n; ++c) {
      normal(c, c) += options.damping + 1e-9;
      rhs[c] += options.damping * (start[legs_[c]] - (*q)[legs_[c]]);
    }
    // Active set: a joint at a limit that the step would push further is frozen and the step
    // solved again, so the other joints take over instead of the solver stalling on the limit.
    std::vector<bool> frozen(static_cast<std::size_t>(n), false);
    Eigen::VectorXd step;
    for (Eigen::Index pass = 0; pass <= n; ++pass) {
      Eigen::MatrixXd reduced = normal;
      Eigen::VectorXd reduced_rhs = rhs;
      for (Eigen::Index c = 0; c < n; ++c) {
        if (!frozen[static_cast<std::size_t>(c)]) continue;
        reduced.row(c).setZero();
        reduced.col(c).setZero();
        reduced(c, c) = 1.0;
        reduced_rhs[c] = 0.0;
      }
      step = reduced.ldlt().solve(reduced_rhs);
      bool changed = false;
      for (Eigen::Index c = 0; c < n; ++c) {
        const robot::Joint& j = model_.joints()[model_.position_joints()[legs_[c]]];
        const double now = (*q)[legs_[c]];
        if (!frozen[static_cast<std::size_t>(c)] &&
            ((now <= j.lower && step[c] < 0) || (now >= j.upper && step[c] > 0))) {
          frozen[static_cast<std::size_t>(c)] = true;
          changed = true;
        }
      }
      if (!changed) break;
    }
    for (Eigen::Index c = 0; c < n; ++c) {
      const robot::Joint& j = model_.joints()[model_.position_joints()[legs_[c]]];
      (*q)[legs_[c]] = std::clamp((*q)[legs_[c]] + step[c], j.lower, j.upper);
    }
    model_.ApplyMimic(q);
  }
  return com_error;
}

}  // namespace odori::balance
