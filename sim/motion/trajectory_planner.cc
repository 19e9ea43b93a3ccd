#include "sim/motion/trajectory_planner.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/text.h"
#include "sim/motion/cubic_interpolation.h"
#include "sim/motion/hierarchical_bspline.h"

namespace odori::motion {
namespace {

std::string JointName(const robot::RobotModel& model, int q_index) {
  return model.joints()[model.position_joints()[q_index]].name;
}

// Whether one joint's values on samples [from, to] stay within its limits, the velocity
// before `from` being v_before.
bool Feasible(const Eigen::Ref<const Eigen::RowVectorXd>& x, Eigen::Index from, Eigen::Index to,
              double dt, double lower, double upper, double vmax, double amax) {
  double v_before = from > 0 ? (x[from] - x[from - 1]) / dt : 0.0;
  for (Eigen::Index k = from; k <= to; ++k) {
    if (x[k] < lower || x[k] > upper) return false;
    if (k + 1 >= x.size()) break;
    const double v = (x[k + 1] - x[k]) / dt;
    if (std::abs(v) > vmax || std::abs(v - v_before) > amax * dt) return false;
    v_before = v;
  }
  return true;
}

// A speed from which a stop within `distance` is always possible at deceleration a when speed
// changes every dt: the discrete form of sqrt(2 a d), less one step of deceleration so that
// the last steps can land on the spot instead of overshooting it.
double BrakingSpeed(double distance, double a, double dt) {
  if (distance <= 0) return 0.0;
  const double h = 0.5 * a * dt;
  const double braking = std::sqrt(2 * a * distance + h * h) - h - a * dt;
  // Within one step of deceleration of the spot, land on it: one more step stops there.
  return std::max(braking, std::min(distance / dt, a * dt));
}

}  // namespace

Result<void> ValidateKeyposes(const robot::RobotModel& model,
                              const std::vector<Keypose>& keyposes) {
  if (keyposes.size() < 2)
    return Error{"routine", "needs at least two keyposes to move between, has " +
                                std::to_string(keyposes.size())};
  for (std::size_t k = 0; k < keyposes.size(); ++k) {
    const Keypose& kp = keyposes[k];
    const std::string where = "keypose " + std::to_string(k);
    if (!std::isfinite(kp.time) || kp.time < 0)
      return Error{where, "time must be a finite number of seconds >= 0"};
    if (k > 0 && !(kp.time > keyposes[k - 1].time))
      return Error{where, "time " + FormatNumber(kp.time) + " s does not come after " +
                              FormatNumber(keyposes[k - 1].time) + " s"};
    if (kp.q.size() != model.num_positions())
      return Error{where, "has " + std::to_string(kp.q.size()) + " joint values, robot " +
                              model.name() + " has " + std::to_string(model.num_positions())};
    for (int i = 0; i < model.num_positions(); ++i) {
      const robot::Joint& j = model.joints()[model.position_joints()[i]];
      if (j.mimic) continue;  // follows its master, whatever the keypose says
      if (!std::isfinite(kp.q[i])) return Error{where + ", joint " + j.name, "is not finite"};
      if (j.type != robot::JointType::kContinuous && j.lower < j.upper &&
          (kp.q[i] < j.lower - 1e-9 || kp.q[i] > j.upper + 1e-9))
        return Error{where + ", joint " + j.name,
                     FormatNumber(kp.q[i]) + " is outside its range [" + FormatNumber(j.lower) +
                         ", " + FormatNumber(j.upper) + "]"};
    }
  }
  return {};
}

Result<PlannedTrajectory> PlanTrajectory(const robot::RobotModel& model,
                                         const std::vector<Keypose>& keyposes,
                                         const TrajectoryOptions& options) {
  if (!(options.sample_period > 0) || options.sample_period > 0.1)
    return Error{"trajectory.sample_period", "must be in (0, 0.1] s"};
  if (options.layers < 1 || options.layers > 12)
    return Error{"trajectory.layers", "must be in 1..12"};
  if (!(options.acceleration_time > 0)) return Error{"trajectory.acceleration_time", "must be > 0"};
  if (!(options.speed_fraction > 0) || options.speed_fraction > 1)
    return Error{"trajectory.speed_fraction", "must be in (0, 1]"};
  ODORI_TRY(ValidateKeyposes(model, keyposes));

  const JointLimits limits = LimitsOf(model, options.acceleration_time, options.speed_fraction);
  const double dt = options.sample_period;
  const int n = model.num_positions();

  // Keypose sample indices: keyposes are moved onto the grid (at most dt/2).
  const double t0 = keyposes.front().time;
  std::vector<Eigen::Index> at;
  std::vector<Knot> knots;
  std::vector<double> keypose_times;
  for (const Keypose& kp : keyposes) {
    Eigen::VectorXd q = kp.q;
    model.ApplyMimic(&q);
    const auto k = static_cast<Eigen::Index>(std::llround((kp.time - t0) / dt));
    if (!at.empty() && k <= at.back())
      return Error{
          "keypose at " + FormatNumber(kp.time) + " s",
          "is closer than one sample period (" + FormatNumber(dt) + " s) to the one before"};
    at.push_back(k);
    knots.push_back({t0 + static_cast<double>(k) * dt, q, {}});
    keypose_times.push_back(knots.back().t);
  }
  auto reference = CubicInterpolation::Through(knots);
  if (!reference.ok()) return reference.error();

  SampledMotion motion;
  motion.t0 = t0;
  motion.dt = dt;
  motion.values.resize(n, at.back() + 1);
  for (Eigen::Index k = 0; k < motion.samples(); ++k)
    motion.values.col(k) = reference->Value(motion.time(k));

  // Layer 1's knots as far apart as the median keypose interval.
  std::vector<double> intervals;
  for (std::size_t k = 1; k < keypose_times.size(); ++k)
    intervals.push_back(keypose_times[k] - keypose_times[k - 1]);
  std::nth_element(intervals.begin(), intervals.begin() + intervals.size() / 2, intervals.end());
  DecompositionOptions decomposition;
  decomposition.layers = options.layers;
  decomposition.coarse_spacing = std::clamp(intervals[intervals.size() / 2], 4 * dt, 2.0);
  decomposition.keyposes = keypose_times;
  decomposition.dense_window = options.keypose_window;
  const std::vector<Eigen::MatrixXd> layers = DecomposeHierarchically(motion, decomposition);
  const int num_layers = static_cast<int>(layers.size());
  // partial[m] = layers 0..m summed; the last equals the reference.
  std::vector<Eigen::MatrixXd> partial(layers.size());
  partial[0] = layers[0];
  for (int m = 1; m < num_layers; ++m) partial[m] = partial[m - 1] + layers[m];

  PlannedTrajectory out;
  out.report.layers = num_layers;
  JointTrajectory& traj = out.trajectory;
  traj.t0 = t0;
  traj.dt = dt;
  traj.q.resize(n, motion.samples());

  const int segments = static_cast<int>(at.size()) - 1;
  std::vector<int> used(static_cast<std::size_t>(segments));
  std::vector<double> weight(static_cast<std::size_t>(segments));
  const Eigen::Index last = motion.samples() - 1;
  std::vector<Eigen::RowVectorXd> joint_partial(layers.size()), joint_layer(layers.size());
  Eigen::RowVectorXd candidate(motion.samples());
  for (int i = 0; i < n; ++i) {
    // This joint's rows, contiguous (the matrices store joints by column).
    for (int m = 0; m < num_layers; ++m) {
      joint_partial[m] = partial[m].row(i);
      joint_layer[m] = layers[m].row(i);
    }
    // Eq. 8 per segment: the most layers, then the largest weight of the last.
    for (int s = 0; s < segments; ++s) {
      const Eigen::Index from = at[s], to = at[s + 1];
      auto feasible = [&](const Eigen::RowVectorXd& x) {
        return Feasible(x, from, to, dt, limits.lower[i], limits.upper[i], limits.velocity[i],
                        limits.acceleration[i]);
      };
      // Feasible reads the segment and one sample either side.
      const Eigen::Index window_from = std::max<Eigen::Index>(0, from - 1);
      const Eigen::Index window = std::min(last, to + 1) - window_from + 1;
      int m = num_layers - 1;
      while (m >= 0 && !feasible(joint_partial[m])) --m;
      used[s] = m + 1;
      weight[s] = 1.0;
      if (m == num_layers - 1 || m < 0) {
        // All layers fit, or not even the coarsest does: scaling layer 1 would pull the joint
        // towards 0 rad, not shrink the motion, so the limit tracker below takes over instead.
        used[s] = m < 0 ? 1 : num_layers;
      } else {
        double lo = 0.0, hi = 1.0;
        for (int it = 0; it < 30; ++it) {
          const double w = 0.5 * (lo + hi);
          candidate.segment(window_from, window) =
              joint_partial[m].segment(window_from, window) +
              w * joint_layer[m + 1].segment(window_from, window);
          if (feasible(candidate)) {
            lo = w;
          } else {
            hi = w;
          }
        }
        used[s] = m + 2;
        weight[s] = lo;
      }
      if (used[s] < num_layers || weight[s] < 1.0)
        out.report.reductions.push_back({s, i, used[s], weight[s]});
    }
    auto segment_value = [&](int s, Eigen::Index k) {
      const int m = used[s] - 1;
      if (weight[s] >= 1.0) return partial[m](i, k);
      return partial[m - 1](i, k) + weight[s] * layers[m](i, k);
    };
    for (int s = 0; s < segments; ++s)
      for (Eigen::Index k = at[s]; k <= at[s + 1]; ++k) traj.q(i, k) = segment_value(s, k);
    // Eq. 9-10 across keyposes whose two sides differ: alpha takes segment A to segment B.
    for (int s = 1; s < segments; ++s) {
      if (used[s] == used[s - 1] && weight[s] == weight[s - 1]) continue;
      const double shorter =
          static_cast<double>(std::min(at[s] - at[s - 1], at[s + 1] - at[s])) * dt;
      const double length = std::min(options.blend_duration, 0.5 * shorter);
      const auto half = static_cast<Eigen::Index>(std::floor(0.5 * length / dt));
      if (half < 1) continue;
      const Eigen::Index start = at[s] - half;
      for (Eigen::Index k = start; k <= at[s] + half; ++k) {
        const double alpha =
            BlendWeight(static_cast<double>(k - start) / static_cast<double>(2 * half));
        traj.q(i, k) = alpha * segment_value(s - 1, k) + (1 - alpha) * segment_value(s, k);
      }
    }
  }
  // Mimic joints take their masters' planned values.
  for (Eigen::Index k = 0; k < traj.samples(); ++k) {
    Eigen::VectorXd q = traj.q.col(k);
    model.ApplyMimic(&q);
    traj.q.col(k) = q;
  }

  const Eigen::Index planned = traj.samples();
  for (int i : EnforceLimits(limits, &traj)) {
    double error = 0.0;
    for (std::size_t k = 0; k < at.size(); ++k)
      error = std::max(error, std::abs(traj.q(i, at[k]) - knots[k].y[i]));
    out.report.filtered.push_back({i, error});
  }
  for (std::size_t k = 0; k < at.size(); ++k)
    out.report.max_keypose_error = std::max(out.report.max_keypose_error,
                                            (traj.q.col(at[k]) - knots[k].y).cwiseAbs().maxCoeff());
  out.report.overrun = static_cast<double>(traj.samples() - planned) * dt;
  if (auto v = CheckLimits(traj, limits, 1e-6))
    return Error{"trajectory, joint " + JointName(model, v->q_index),
                 "could not be kept within its " + v->what + " limit (" + FormatNumber(v->value) +
                     " vs " + FormatNumber(v->limit) + ")"};
  return out;
}

std::vector<int> EnforceLimits(const JointLimits& limits, JointTrajectory* trajectory) {
  const double dt = trajectory->dt;
  const Eigen::Index samples = trajectory->samples();
  std::vector<int> changed;
  std::vector<Eigen::RowVectorXd> rows(static_cast<std::size_t>(trajectory->q.rows()));
  Eigen::Index longest = samples;
  for (Eigen::Index i = 0; i < trajectory->q.rows(); ++i) {
    const Eigen::RowVectorXd ref = trajectory->q.row(i);
    const double lo = limits.lower[i], hi = limits.upper[i];
    const double vmax = limits.velocity[i], amax = limits.acceleration[i];
    if (Feasible(ref, 0, samples - 1, dt, lo, hi, vmax, amax) &&
        (samples < 2 || std::abs(ref[samples - 1] - ref[samples - 2]) <= amax * dt * dt)) {
      rows[i] = ref;
      continue;
    }
    changed.push_back(static_cast<int>(i));
    std::vector<double> x{std::clamp(ref[0], lo, hi)};
    double v = 0.0;
    const double target_end = std::clamp(ref[samples - 1], lo, hi);
    // Follow the reference, then hold its last value until at rest there (at most 5 s more).
    const Eigen::Index cap = samples + static_cast<Eigen::Index>(5.0 / dt);
    for (Eigen::Index k = 0; k + 1 < cap; ++k) {
      const double now = x.back();
      const bool following = k + 1 < samples;
      const double goal = following ? std::clamp(ref[k + 1], lo, hi) : target_end;
      const double v_ref = following ? (goal - std::clamp(ref[k], lo, hi)) / dt : 0.0;
      if (!following && std::abs(goal - now) < 1e-12 && std::abs(v) <= amax * dt) break;
      // Feed the reference's speed forward and close the remaining gap no faster than a stop
      // at the gap's end allows.
      const double gap = goal - v_ref * dt - now;
      const double correction =
          std::copysign(std::min(std::abs(gap) / dt, BrakingSpeed(std::abs(gap), amax, dt)), gap);
      double v_next = std::clamp(v_ref + correction, -vmax, vmax);
      v_next = std::min(v_next, std::max(BrakingSpeed(hi - now, amax, dt), 0.0));
      v_next = std::max(v_next, -std::max(BrakingSpeed(now - lo, amax, dt), 0.0));
      v_next = std::clamp(v_next, v - amax * dt, v + amax * dt);
      v = v_next;
      x.push_back(std::clamp(now + v * dt, lo, hi));
      v = (x.back() - now) / dt;
    }
    Eigen::RowVectorXd row(static_cast<Eigen::Index>(x.size()));
    for (std::size_t k = 0; k < x.size(); ++k) row[static_cast<Eigen::Index>(k)] = x[k];
    longest = std::max(longest, row.size());
    rows[i] = std::move(row);
  }
  if (changed.empty()) return changed;
  Eigen::MatrixXd q(trajectory->q.rows(), longest);
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    const Eigen::RowVectorXd& row = rows[i];
    q.row(i).head(row.size()) = row;
    if (row.size() < longest) q.row(i).tail(longest - row.size()).setConstant(row[row.size() - 1]);
  }
  trajectory->q = std::move(q);
  return changed;
}

}  // namespace odori::motion
