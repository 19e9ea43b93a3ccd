#include "sim/motion/dance_rhythm.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/check.h"

namespace odori::motion {
namespace {

// The speed convolved with a normalised Gaussian of `sigma` samples, truncated at 3 sigma,
// edges renormalised.
std::vector<double> Smoothed(const std::vector<double>& v, double sigma) {
  if (sigma <= 0 || v.size() < 3) return v;
  const int half = static_cast<int>(std::ceil(3 * sigma));
  std::vector<double> kernel(2 * half + 1);
  for (int i = -half; i <= half; ++i) kernel[i + half] = std::exp(-0.5 * i * i / (sigma * sigma));
  std::vector<double> out(v.size());
  const int n = static_cast<int>(v.size());
  for (int k = 0; k < n; ++k) {
    double sum = 0, weight = 0;
    for (int i = std::max(-half, -k); i <= std::min(half, n - 1 - k); ++i) {
      sum += kernel[i + half] * v[k + i];
      weight += kernel[i + half];
    }
    out[k] = sum / weight;
  }
  return out;
}

}  // namespace

std::vector<double> JointSpeeds(const JointTrajectory& trajectory, const std::vector<int>& rows) {
  const Eigen::Index n = trajectory.samples();
  std::vector<double> speed(static_cast<std::size_t>(n), 0.0);
  if (n < 2) return speed;
  for (Eigen::Index s = 0; s < n; ++s) {
    const Eigen::Index a = std::max<Eigen::Index>(0, s - 1), b = std::min(n - 1, s + 1);
    const double span = trajectory.dt * static_cast<double>(b - a);
    double sum = 0;
    if (rows.empty()) {
      sum = (trajectory.q.col(b) - trajectory.q.col(a)).squaredNorm();
    } else {
      for (int r : rows) {
        const double d = trajectory.q(r, b) - trajectory.q(r, a);
        sum += d * d;
      }
    }
    speed[static_cast<std::size_t>(s)] = std::sqrt(sum) / span;
  }
  return speed;
}

std::vector<double> KinematicBeats(const JointTrajectory& trajectory,
                                   const KinematicBeatOptions& options) {
  const std::vector<double> v =
      Smoothed(JointSpeeds(trajectory, options.rows), options.smoothing / trajectory.dt);
  std::vector<double> beats;
  const int n = static_cast<int>(v.size());
  if (n < 3) return beats;
  const double top = *std::max_element(v.begin(), v.end());
  if (!(top > 0)) return beats;
  const double need = options.min_prominence * top;
  constexpr double kOpen = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n;) {
    // A flat run [k, end) lower than both of its neighbours is one minimum; the motion's ends
    // count as higher than anything beyond them.
    int end = k + 1;
    while (end < n && v[end] == v[k]) ++end;
    const bool everything = k == 0 && end == n;
    if (everything || (k > 0 && !(v[k - 1] > v[k])) || (end < n && !(v[end] > v[k]))) {
      k = end;
      continue;
    }
    // Prominence: the highest speed on each side before the speed drops below this one.
    double left = k == 0 ? kOpen : v[k], right = end == n ? kOpen : v[k];
    for (int i = k - 1; i >= 0 && v[i] >= v[k]; --i) left = std::max(left, v[i]);
    for (int i = end; i < n && v[i] >= v[k]; ++i) right = std::max(right, v[i]);
    if (std::min(left, right) - v[k] >= need) {
      const double middle = 0.5 * static_cast<double>(k + end - 1);
      beats.push_back(trajectory.t0 + trajectory.dt * middle);
    }
    k = end;
  }
  return beats;
}

double BeatAlignmentScore(const std::vector<double>& music_beats,
                          const std::vector<double>& kinematic_beats, double sigma) {
  ODORI_CHECK(sigma > 0);
  if (music_beats.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (kinematic_beats.empty()) return 0.0;
  std::vector<double> sorted = kinematic_beats;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0;
  for (double t : music_beats) {
    // The nearest kinematic beat is one of the two around t.
    const auto it = std::lower_bound(sorted.begin(), sorted.end(), t);
    double d = std::numeric_limits<double>::infinity();
    if (it != sorted.end()) d = *it - t;
    if (it != sorted.begin()) d = std::min(d, t - *std::prev(it));
    sum += std::exp(-d * d / (2 * sigma * sigma));
  }
  return sum / static_cast<double>(music_beats.size());
}

FootSkating MeasureFootSkating(const std::vector<FootTrack>& feet, double slide_speed) {
  FootSkating out;
  for (const FootTrack& f : feet) {
    const std::size_t n = std::min({f.time.size(), f.p_W.size(), f.contact.size()});
    for (std::size_t k = 1; k < n; ++k) {
      if (!f.contact[k] || !f.contact[k - 1]) continue;
      const double dt = f.time[k] - f.time[k - 1];
      if (!(dt > 0)) continue;
      const double speed = (f.p_W[k] - f.p_W[k - 1]).head<2>().norm() / dt;
      ++out.contact_samples;
      out.max_slide_speed = std::max(out.max_slide_speed, speed);
      if (speed > slide_speed) ++out.sliding_samples;
    }
  }
  if (out.contact_samples > 0)
    out.fraction =
        static_cast<double>(out.sliding_samples) / static_cast<double>(out.contact_samples);
  return out;
}

}  // namespace odori::motion
