#include "sim/balance/compensation.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace odori::balance {
namespace {

std::vector<JointChange> Changes(const robot::RobotModel& model, const std::vector<int>& legs,
                                 const Eigen::MatrixXd& before, const Eigen::MatrixXd& after) {
  std::vector<JointChange> out;
  for (int i : legs) {
    const double change = (after.row(i) - before.row(i)).cwiseAbs().maxCoeff();
    if (change > 1e-9) out.push_back({model.joints()[model.position_joints()[i]].name, i, change});
  }
  std::sort(out.begin(), out.end(),
            [](const JointChange& a, const JointChange& b) { return a.max_change > b.max_change; });
  return out;
}

// Solves d_k - a (d_k+1 - 2 d_k + d_k-1) = e_k with zero slope at both ends (Thomas algorithm).
std::vector<double> SolveCartTable(const std::vector<double>& e, double a) {
  const std::size_t n = e.size();
  std::vector<double> c(n), d(n), x(n);
  if (n == 0) return x;
  if (n == 1) return e;
  auto diagonal = [&](std::size_t k) { return (k == 0 || k + 1 == n) ? 1 + a : 1 + 2 * a; };
  c[0] = -a / diagonal(0);
  d[0] = e[0] / diagonal(0);
  for (std::size_t k = 1; k < n; ++k) {
    const double m = diagonal(k) + a * c[k - 1];
    c[k] = -a / m;
    d[k] = (e[k] + a * d[k - 1]) / m;
  }
  x[n - 1] = d[n - 1];
  for (std::size_t k = n - 1; k-- > 0;) x[k] = d[k] - c[k] * x[k + 1];
  return x;
}

}  // namespace

StaticResult CompensateStatic(const LegIk& ik, const Eigen::VectorXd& q, double margin) {
  const robot::RobotModel& model = *ik.model();
  robot::KinematicsData data(model);
  StaticResult out;
  out.q = q;
  const Stance stance = PlaceOnGround(model, ik.feet(), q, &data);
  out.margin_before = stance.com_margin();
  out.margin_after = out.margin_before;
  if (out.margin_before >= margin) {
    out.balanced = true;
    return out;
  }
  // Aim a little deeper than asked, so that the re-placed stance still clears the margin.
  const Eigen::Vector2d target =
      ClosestInside(stance.polygon, stance.p_WCom.head<2>(), margin + 5e-4);
  LegIk::Options options;
  options.max_iterations = 100;
  ik.MoveCom(stance, target, &out.q, options);
  const Stance after = PlaceOnGround(model, ik.feet(), out.q, &data, {stance.base_foot});
  out.margin_after = after.com_margin();
  out.balanced = out.margin_after >= margin - 1e-4;
  out.changes = Changes(model, ik.leg_positions(), q, out.q);
  return out;
}

double PlannedBalance::min_zmp_margin() const {
  double m = std::numeric_limits<double>::infinity();
  for (double v : zmp_margin) m = std::min(m, v);
  return m;
}

double PlannedBalance::min_com_margin() const {
  double m = std::numeric_limits<double>::infinity();
  for (const Stance& s : stances) m = std::min(m, s.com_margin());
  return m;
}

PlannedBalance PlanBalance(const LegIk& ik, const motion::JointTrajectory& trajectory,
                           double gravity) {
  const robot::RobotModel& model = *ik.model();
  const std::vector<Foot>& feet = ik.feet();
  robot::KinematicsData data(model);
  PlannedBalance out;
  const Eigen::Index samples = trajectory.samples();
  const auto num_links = static_cast<Eigen::Index>(model.links().size());
  // Per sample, in the root frame: link COMs, and every sole's pose.
  Eigen::MatrixXd com_root(3 * num_links, samples);
  std::vector<std::vector<Eigen::Isometry3d>> sole_root(static_cast<std::size_t>(samples));
  std::vector<Eigen::Vector3d> total_com_root(static_cast<std::size_t>(samples));
  // Which foot carries each sample: a foot can when, flat on the ground, no other foot goes
  // into it. Keep the base while it can, and switch to the one that can for longest: switching
  // needlessly (say to a foot about to lift) would make the body jump between samples.
  const auto num_feet = static_cast<Eigen::Index>(feet.size());
  const StanceTolerance tolerance;
  Eigen::MatrixXi run = Eigen::MatrixXi::Zero(num_feet, samples + 1);
  for (Eigen::Index k = samples; k-- > 0;) {
    robot::ForwardKinematics(model, trajectory.q.col(k), &data);
    sole_root[k] = SolePoses(feet, data);
    total_com_root[k] = data.p_WCom;
    for (Eigen::Index f = 0; f < num_feet; ++f)
      if (Penetration(feet, sole_root[k], static_cast<int>(f)) <= tolerance.height)
        run(f, k) = run(f, k + 1) + 1;
    for (Eigen::Index l = 0; l < num_links; ++l)
      com_root.block<3, 1>(3 * l, k) = data.X_WL[l] * model.links()[l].inertial.p_LCom;
  }
  std::vector<Eigen::Isometry3d> soles(feet.size());
  int base = -1;
  for (Eigen::Index k = 0; k < samples; ++k) {
    if (base < 0 || run(base, k) == 0) {
      Eigen::Index longest = 0;
      run.col(k).maxCoeff(&longest);
      base = static_cast<int>(longest);
    }
    Stance stance = StanceOf(feet, sole_root[k], total_com_root[k], {base},
                             k == 0 ? Eigen::Isometry3d::Identity() : soles[base]);
    base = stance.base_foot;
    for (std::size_t f = 0; f < feet.size(); ++f) soles[f] = stance.X_WR * sole_root[k][f];
    out.stances.push_back(std::move(stance));
  }
  // Accelerations by central differences with the three samples seen from the middle one's base
  // foot, fixed where it stands: a change of base foot between samples (the body pivoting onto
  // the other foot) would otherwise read as a jump.
  const double dt = trajectory.dt;
  Eigen::Matrix3Xd window[3];
  for (Eigen::Index k = 0; k < samples; ++k) {
    const Stance& stance = out.stances[static_cast<std::size_t>(k)];
    const int b = stance.base_foot;
    const Eigen::Isometry3d X_WB = stance.X_WR * sole_root[k][b];
    for (int w = 0; w < 3; ++w) {
      const Eigen::Index j = std::clamp<Eigen::Index>(k + w - 1, 0, samples - 1);
      const Eigen::Isometry3d X_WR = X_WB * sole_root[j][b].inverse();
      const Eigen::Matrix3Xd local = com_root.col(j).reshaped(3, num_links);
      window[w] = (X_WR.linear() * local).colwise() + X_WR.translation();
    }
    double num_x = 0, num_y = 0, den = 0;
    for (Eigen::Index l = 0; l < num_links; ++l) {
      const double m = model.links()[l].inertial.mass;
      if (m <= 0) continue;
      const Eigen::Vector3d p = window[1].col(l);
      Eigen::Vector3d acc = Eigen::Vector3d::Zero();
      if (k > 0 && k + 1 < samples) acc = (window[2].col(l) - 2 * p + window[0].col(l)) / (dt * dt);
      num_x += m * (p.x() * (acc.z() + gravity) - p.z() * acc.x());
      num_y += m * (p.y() * (acc.z() + gravity) - p.z() * acc.y());
      den += m * (acc.z() + gravity);
    }
    const Eigen::Vector2d zmp(num_x / den, num_y / den);
    out.zmp.push_back(zmp);
    out.zmp_margin.push_back(SignedMargin(out.stances[static_cast<std::size_t>(k)].polygon, zmp));
  }
  return out;
}

ZmpResult CompensateZmp(const LegIk& ik, motion::JointTrajectory* trajectory,
                        const ZmpOptions& options) {
  const robot::RobotModel& model = *ik.model();
  const Eigen::MatrixXd original = trajectory->q;
  ZmpResult out;
  PlannedBalance planned = PlanBalance(ik, *trajectory, options.gravity);
  out.min_margin_before = planned.min_zmp_margin();
  out.min_margin_after = out.min_margin_before;
  const std::size_t samples = planned.zmp.size();
  motion::JointTrajectory best = *trajectory;
  LegIk::Options ik_options;
  ik_options.max_iterations = 3;
  ik_options.com_tolerance = 2e-5;
  while (out.min_margin_after < options.margin - options.tolerance &&
         out.iterations < options.max_iterations) {
    ++out.iterations;
    std::vector<double> ex(samples), ey(samples);
    double height = 0.0;
    for (std::size_t k = 0; k < samples; ++k) {
      const Eigen::Vector2d desired =
          ClosestInside(planned.stances[k].polygon, planned.zmp[k], options.margin + 5e-4);
      ex[k] = desired.x() - planned.zmp[k].x();
      ey[k] = desired.y() - planned.zmp[k].y();
      height += planned.stances[k].p_WCom.z();
    }
    height /= static_cast<double>(samples);
    const double a = height / (options.gravity * trajectory->dt * trajectory->dt);
    const std::vector<double> dx = SolveCartTable(ex, a), dy = SolveCartTable(ey, a);
    Eigen::MatrixXd moved = trajectory->q;
    for (std::size_t k = 0; k < samples; ++k) {
      const Eigen::Vector2d shift(dx[k], dy[k]);
      if (shift.norm() < 1e-5) continue;
      Eigen::VectorXd q = moved.col(static_cast<Eigen::Index>(k));
      ik.MoveCom(planned.stances[k], planned.stances[k].p_WCom.head<2>() + shift, &q, ik_options);
      moved.col(static_cast<Eigen::Index>(k)) = q;
    }
    trajectory->q = std::move(moved);
    PlannedBalance next = PlanBalance(ik, *trajectory, options.gravity);
    if (next.min_zmp_margin() <= out.min_margin_after) {
      // No better than before (the IK could not follow, or the linear model broke down): keep
      // the best motion found and stop.
      *trajectory = best;
      break;
    }
    best = *trajectory;
    planned = std::move(next);
    out.min_margin_after = planned.min_zmp_margin();
  }
  out.converged = out.min_margin_after >= options.margin - options.tolerance;
  out.min_com_margin_after = planned.min_com_margin();
  out.changes = Changes(model, ik.leg_positions(), original, trajectory->q);
  return out;
}

}  // namespace odori::balance
