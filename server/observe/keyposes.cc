#include "server/observe/keyposes.h"

#include <algorithm>
#include <cmath>

namespace odori::observe {
namespace {

// The beat nearest to t within the window, or -1.
int NearestBeat(const std::vector<double>& beats, double t, double window) {
  int best = -1;
  for (std::size_t b = 0; b < beats.size(); ++b)
    if (std::abs(beats[b] - t) <= window &&
        (best < 0 || std::abs(beats[b] - t) < std::abs(beats[static_cast<std::size_t>(best)] - t)))
      best = static_cast<int>(b);
  return best;
}

struct Segment {
  int from = -1, to = -1;
  double mass_share = 0.0;
};

// The segments' weighted middles, or the mean of every joint without segments.
Eigen::Vector3d CentreOfMass(const std::vector<Eigen::Isometry3d>& poses,
                             const std::vector<Segment>& body) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (const Segment& s : body) {
    sum += 0.5 * s.mass_share *
           (poses[static_cast<std::size_t>(s.from)].translation() +
            poses[static_cast<std::size_t>(s.to)].translation());
    mass += s.mass_share;
  }
  if (mass > 0) return sum / mass;
  for (const auto& p : poses) sum += p.translation();
  return sum / static_cast<double>(poses.size());
}

}  // namespace

double TypicalSpeed(std::vector<double> speeds) {
  if (speeds.empty()) return 0.0;
  const auto at = static_cast<std::ptrdiff_t>(0.95 * static_cast<double>(speeds.size() - 1));
  std::nth_element(speeds.begin(), speeds.begin() + at, speeds.end());
  return speeds[static_cast<std::size_t>(at)];
}

std::vector<double> Speeds(const std::vector<Eigen::Vector3d>& p, double dt) {
  std::vector<double> v(p.size(), 0.0);
  if (p.size() < 2) return v;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = std::min(k + 1, p.size() - 1);
    v[k] = (p[b] - p[a]).norm() / (static_cast<double>(b - a) * dt);
  }
  return v;
}

std::vector<Eigen::Index> PauseCandidates(const std::vector<double>& speed, double min_speed,
                                          double max_speed) {
  std::vector<Eigen::Index> out;
  double peak_since = 0.0;  // fastest since the last candidate
  const auto n = static_cast<Eigen::Index>(speed.size());
  for (Eigen::Index k = 0; k < n; ++k) {
    const double v = speed[static_cast<std::size_t>(k)];
    peak_since = std::max(peak_since, v);
    const bool minimum = (k == 0 || v <= speed[static_cast<std::size_t>(k - 1)]) &&
                         (k + 1 == n || v < speed[static_cast<std::size_t>(k + 1)]);
    if (!minimum || v >= min_speed) continue;
    if (!out.empty() && peak_since <= max_speed) {
      // No real motion since the last candidate: one pause, keep its slowest moment.
      if (v < speed[static_cast<std::size_t>(out.back())]) out.back() = k;
    } else {
      out.push_back(k);
    }
    peak_since = 0.0;
  }
  return out;
}

std::vector<double> CombineWithBeats(const std::vector<std::vector<double>>& effectors,
                                     const std::vector<double>& com,
                                     const std::vector<double>& beats, double window) {
  std::vector<int> effector_votes(beats.size(), 0);
  std::vector<bool> com_vote(beats.size(), false);
  for (const std::vector<double>& sequence : effectors) {
    std::vector<bool> seen(beats.size(), false);
    for (double t : sequence) {
      const int b = NearestBeat(beats, t, window);
      if (b >= 0) seen[static_cast<std::size_t>(b)] = true;
    }
    for (std::size_t b = 0; b < beats.size(); ++b) effector_votes[b] += seen[b];
  }
  for (double t : com) {
    const int b = NearestBeat(beats, t, window);
    if (b >= 0) com_vote[static_cast<std::size_t>(b)] = true;
  }
  std::vector<double> out;
  for (std::size_t b = 0; b < beats.size(); ++b)
    if (com_vote[b] && effector_votes[b] >= 2) out.push_back(beats[b]);
  return out;
}

std::vector<double> KeyposesOnBeats(const KeyposeDetection& d, const std::vector<double>& beats) {
  std::vector<double> out;
  if (!d.candidates.empty()) {
    const std::vector<std::vector<double>> effectors(d.candidates.begin(), d.candidates.end() - 1);
    out = CombineWithBeats(effectors, d.candidates.back(), beats, d.window);
  }
  for (const Hold& h : d.holds)
    for (double b : beats)
      if (b >= h.from && b <= h.to) out.push_back(b);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

Result<KeyposeDetection> DetectKeyposes(const BvhMotion& motion, const std::vector<double>& beats,
                                        const KeyposeOptions& o) {
  std::vector<int> hands, feet;
  for (const std::string& name : o.hands) {
    const int j = motion.Find(name);
    if (j < 0) return Error{"skeleton", "has no hand joint '" + name + "'"};
    hands.push_back(j);
  }
  for (const std::string& name : o.feet) {
    const int j = motion.Find(name);
    if (j < 0) return Error{"skeleton", "has no foot joint '" + name + "'"};
    feet.push_back(j);
  }
  std::vector<Segment> body;
  for (const BodySegment& s : o.body) {
    const int from = motion.Find(s.from), to = motion.Find(s.to);
    if (from < 0 || to < 0)
      return Error{"skeleton",
                   "has no joint '" + (from < 0 ? s.from : s.to) + "' for the centre of mass"};
    body.push_back({from, to, s.mass_share});
  }
  const auto frames = static_cast<std::size_t>(motion.frames.rows());
  std::vector<std::vector<Eigen::Vector3d>> hand_paths(hands.size()), foot_paths(feet.size());
  std::vector<Eigen::Vector3d> com(frames);
  for (std::size_t k = 0; k < frames; ++k) {
    const auto poses = JointPoses(motion, static_cast<Eigen::Index>(k));
    const Eigen::Isometry3d body_inverse = poses[0].inverse();
    for (std::size_t h = 0; h < hands.size(); ++h)
      hand_paths[h].push_back(body_inverse *
                              poses[static_cast<std::size_t>(hands[h])].translation());
    for (std::size_t f = 0; f < feet.size(); ++f)
      foot_paths[f].push_back(poses[static_cast<std::size_t>(feet[f])].translation());
    com[k] = CentreOfMass(poses, body);
  }
  KeyposeDetection d;
  d.window = o.window;
  auto add = [&](const std::string& name, const std::vector<Eigen::Vector3d>& path) {
    d.sequences.push_back(name);
    d.speeds.push_back(Speeds(path, motion.frame_time));
  };
  for (std::size_t h = 0; h < hands.size(); ++h) add(o.hands[h], hand_paths[h]);
  for (std::size_t f = 0; f < feet.size(); ++f) add(o.feet[f], foot_paths[f]);
  add("centre of mass", com);

  // Thresholds relative to how fast each part usually moves, a still one's to the fastest's.
  std::vector<double> typical;
  for (const auto& s : d.speeds) typical.push_back(TypicalSpeed(s));
  const double fastest = *std::max_element(typical.begin(), typical.end());
  std::vector<double> lows;
  for (std::size_t s = 0; s < d.speeds.size(); ++s) {
    const double reference = std::max(typical[s], 0.1 * fastest);
    const double lo = o.min_speed > 0 ? o.min_speed : o.min_share * reference;
    const double hi = o.max_speed > 0 ? o.max_speed : o.max_share * reference;
    lows.push_back(lo);
    std::vector<double> times;
    for (Eigen::Index k : PauseCandidates(d.speeds[s], lo, hi))
      times.push_back(static_cast<double>(k) * motion.frame_time);
    d.candidates.push_back(std::move(times));
  }

  // Holds: every part under its threshold for at least min_hold.
  auto still = [&](std::size_t f) {
    for (std::size_t s = 0; s < d.speeds.size(); ++s)
      if (!(d.speeds[s][f] < lows[s])) return false;
    return true;
  };
  for (std::size_t k = 0; k < frames;) {
    if (!still(k)) {
      ++k;
      continue;
    }
    std::size_t end = k;
    while (end + 1 < frames && still(end + 1)) ++end;
    const Hold h{static_cast<double>(k) * motion.frame_time,
                 static_cast<double>(end) * motion.frame_time};
    if (h.to - h.from >= o.min_hold) d.holds.push_back(h);
    k = end + 1;
  }
  d.times = KeyposesOnBeats(d, beats);
  return d;
}

}  // namespace odori::observe
