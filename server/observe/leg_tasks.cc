#include "server/observe/leg_tasks.h"

#include <algorithm>
#include <cmath>

#include "sim/motion/cubic_interpolation.h"

namespace odori::observe {
namespace {

using Path = std::vector<Eigen::Vector3d>;

double Speed(const Path& p, std::size_t k, double dt) {
  const std::size_t a = k == 0 ? 0 : k - 1, b = std::min(k + 1, p.size() - 1);
  return b > a ? (p[b] - p[a]).norm() / (static_cast<double>(b - a) * dt) : 0.0;
}

// The plain cubic between two points at rest, evaluated at t (Eq. 3 with n = 2).
Eigen::Vector3d Plain(double t0, const Eigen::Vector3d& a, double tf, const Eigen::Vector3d& b,
                      double t) {
  const double s = std::clamp((t - t0) / (tf - t0), 0.0, 1.0);
  return a + (b - a) * (s * s * (3 - 2 * s));
}

LegTask Stand(double t0, double tf) {
  LegTask stand;
  stand.t0 = stand.t1 = t0;
  stand.tf = tf;
  return stand;
}

// Eq. 1 on one foot: runs of frames faster than v_step that travel at least l_step.
std::vector<LegTask> Steps(const Path& foot, double dt, LegTaskKind kind, const LegTaskOptions& o) {
  std::vector<LegTask> out;
  std::size_t k = 0;
  while (k < foot.size()) {
    if (Speed(foot, k, dt) < o.v_step) {
      ++k;
      continue;
    }
    const std::size_t start = k;
    double travelled = 0.0;
    while (k < foot.size() && Speed(foot, k, dt) >= o.v_step)
      travelled += Speed(foot, k++, dt) * dt;
    const std::size_t end = k - 1;
    if (travelled < o.l_step || end <= start) continue;
    LegTask step;
    step.kind = kind;
    step.t0 = static_cast<double>(start) * dt;
    step.tf = static_cast<double>(end) * dt;
    step.stride = foot[end] - foot[start];
    // Eq. 4: where the path strays most from the plain cubic between its ends.
    double worst = 0.0;
    std::size_t at = start;
    for (std::size_t i = start; i <= end; ++i) {
      const double d =
          (Plain(step.t0, foot[start], step.tf, foot[end], static_cast<double>(i) * dt) - foot[i])
              .norm();
      if (d > worst) {
        worst = d;
        at = i;
      }
    }
    step.t1 = static_cast<double>(at) * dt;
    if (worst > o.d_step) step.mid_point = foot[at];
    out.push_back(step);
  }
  return out;
}

}  // namespace

std::vector<LegTask> RecognizeLegTasks(const Path& left_foot, const Path& right_foot,
                                       const Path& waist, double dt, const LegTaskOptions& o) {
  const std::size_t n = std::min({left_foot.size(), right_foot.size(), waist.size()});
  if (n < 2) return {};
  std::vector<LegTask> tasks = Steps(left_foot, dt, LegTaskKind::kLeftStep, o);
  for (const LegTask& t : Steps(right_foot, dt, LegTaskKind::kRightStep, o)) tasks.push_back(t);
  // Frames a STEP covers are not looked at again.
  std::vector<bool> taken(n, false);
  for (const LegTask& t : tasks)
    for (auto k = static_cast<std::size_t>(std::lround(t.t0 / dt));
         k <= std::min(n - 1, static_cast<std::size_t>(std::lround(t.tf / dt))); ++k)
      taken[k] = true;
  // Eq. 2 in the rest: the waist falling then rising, by at least l_squat in all.
  std::vector<double> vz(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = std::min(k + 1, n - 1);
    vz[k] = (waist[b].z() - waist[a].z()) / (static_cast<double>(b - a) * dt);
  }
  const double still = 1e-3;  // m/s below which the waist counts as not moving vertically
  std::size_t k = 0;
  while (k < n) {
    if (taken[k] || vz[k] >= -still) {
      ++k;
      continue;
    }
    const std::size_t start = k;
    while (k < n && !taken[k] && vz[k] < -still) ++k;
    const std::size_t lowest = k == 0 ? 0 : k - 1;
    while (k < n && !taken[k] && std::abs(vz[k]) <= still) ++k;  // a held bottom
    if (k >= n || taken[k] || vz[k] <= still) continue;
    while (k < n && !taken[k] && vz[k] > still) ++k;
    const std::size_t end = k - 1;
    double travelled = 0.0;
    for (std::size_t i = start; i <= end; ++i) travelled += std::abs(vz[i]) * dt;
    if (travelled < o.l_squat) continue;
    LegTask squat;
    squat.kind = LegTaskKind::kSquat;
    squat.t0 = static_cast<double>(start) * dt;
    squat.t1 = static_cast<double>(lowest) * dt;
    squat.tf = static_cast<double>(end) * dt;
    squat.stride = Eigen::Vector3d(0, 0, waist[lowest].z() - waist[start].z());
    tasks.push_back(squat);
  }
  std::sort(tasks.begin(), tasks.end(),
            [](const LegTask& a, const LegTask& b) { return a.t0 < b.t0; });
  // STAND fills every gap.
  std::vector<LegTask> out;
  double t = 0.0;
  const double end_time = static_cast<double>(n - 1) * dt;
  for (const LegTask& task : tasks) {
    if (task.t0 > t + dt / 2) out.push_back(Stand(t, task.t0));
    out.push_back(task);
    t = std::max(t, task.tf);
  }
  if (end_time > t + dt / 2) out.push_back(Stand(t, end_time));
  return out;
}

std::vector<Eigen::Vector3d> StepTrajectory(const LegTask& step, const Eigen::Vector3d& start,
                                            const Eigen::Vector3d& mid_velocity, double dt) {
  std::vector<motion::Knot> knots = {{step.t0, start, {}}};
  if (step.mid_point && step.t1 > step.t0 && step.t1 < step.tf)
    knots.push_back({step.t1, *step.mid_point, mid_velocity});
  knots.push_back({step.tf, start + step.stride, {}});
  auto f = motion::CubicInterpolation::Through(knots);
  std::vector<Eigen::Vector3d> out;
  if (!f.ok()) return out;
  for (double t = step.t0; t <= step.tf + 1e-9; t += dt) out.push_back(f->Value(t));
  return out;
}

const char* LegTaskName(LegTaskKind kind) {
  switch (kind) {
    case LegTaskKind::kStand:
      return "STAND";
    case LegTaskKind::kSquat:
      return "SQUAT";
    case LegTaskKind::kLeftStep:
      return "L-STEP";
    case LegTaskKind::kRightStep:
      return "R-STEP";
  }
  return "?";
}

FootPaths ModelFootPaths(const std::vector<LegTask>& tasks,
                         const std::vector<Eigen::Vector3d>& left_foot,
                         const std::vector<Eigen::Vector3d>& right_foot, double dt) {
  FootPaths model{left_foot, right_foot};
  const std::size_t n = std::min(left_foot.size(), right_foot.size());
  if (n == 0) return model;
  auto frame = [&](double t) {
    return std::min(static_cast<std::size_t>(std::max(0.0, std::round(t / dt))), n - 1);
  };
  for (const LegTask& task : tasks) {
    const std::size_t f0 = frame(task.t0), ff = frame(task.tf);
    const bool left_swings = task.kind == LegTaskKind::kLeftStep;
    const bool right_swings = task.kind == LegTaskKind::kRightStep;
    for (std::size_t f = f0; f <= ff; ++f) {
      if (!left_swings) model.left[f] = left_foot[f0];
      if (!right_swings) model.right[f] = right_foot[f0];
    }
    if (!left_swings && !right_swings) continue;
    const std::vector<Eigen::Vector3d>& swing = left_swings ? left_foot : right_foot;
    std::vector<Eigen::Vector3d>& out = left_swings ? model.left : model.right;
    const std::size_t m = frame(task.t1), a = m == 0 ? 0 : m - 1, b = std::min(m + 1, n - 1);
    const Eigen::Vector3d mid_velocity =
        b > a ? Eigen::Vector3d((swing[b] - swing[a]) / (static_cast<double>(b - a) * dt))
              : Eigen::Vector3d::Zero();
    const auto path = StepTrajectory(task, swing[f0], mid_velocity, dt);
    for (std::size_t i = 0; i < path.size() && f0 + i < n; ++i) out[f0 + i] = path[i];
  }
  return model;
}

}  // namespace odori::observe
