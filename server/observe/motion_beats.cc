#include "server/observe/motion_beats.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "server/observe/keyposes.h"

namespace odori::observe {
namespace {

// The mean of v over the `half` samples either side of each sample (fewer at the ends).
std::vector<double> MovingMean(const std::vector<double>& v, std::size_t half) {
  std::vector<double> prefix(v.size() + 1, 0.0);
  for (std::size_t i = 0; i < v.size(); ++i) prefix[i + 1] = prefix[i] + v[i];
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::size_t from = i > half ? i - half : 0, to = std::min(v.size(), i + half + 1);
    out[i] = (prefix[to] - prefix[from]) / static_cast<double>(to - from);
  }
  return out;
}

// The comb filter: how strongly the curve repeats at `bpm`, summed over Hann windows of
// `length` samples starting at `starts`, each window's mean removed.
double CombStrength(const std::vector<double>& curve, const std::vector<std::size_t>& starts,
                    const std::vector<double>& hann, double bpm, double frame_time) {
  const double omega = 2 * std::numbers::pi * bpm / 60.0 * frame_time;
  const std::complex<double> step = std::polar(1.0, -omega);
  double total = 0.0;
  for (std::size_t start : starts) {
    double mean = 0.0, weight = 0.0;
    for (std::size_t i = 0; i < hann.size(); ++i) {
      mean += hann[i] * curve[start + i];
      weight += hann[i];
    }
    mean /= weight;
    std::complex<double> phasor = 1.0, sum = 0.0;
    for (std::size_t i = 0; i < hann.size(); ++i) {
      sum += hann[i] * (curve[start + i] - mean) * phasor;
      phasor *= step;
    }
    total += std::abs(sum);
  }
  return total;
}

}  // namespace

std::vector<double> BodySpeed(const std::vector<std::vector<double>>& speeds, double frame_time,
                              double smoothing) {
  if (speeds.empty()) return {};
  std::vector<double> typical;
  for (const std::vector<double>& s : speeds) typical.push_back(TypicalSpeed(s));
  const double fastest = *std::max_element(typical.begin(), typical.end());
  std::vector<double> body(speeds.front().size(), 0.0);
  for (std::size_t s = 0; s < speeds.size(); ++s) {
    const double scale = std::max(typical[s], 0.1 * fastest);
    if (!(scale > 0)) continue;  // nothing moves at all
    for (std::size_t f = 0; f < body.size() && f < speeds[s].size(); ++f)
      body[f] += speeds[s][f] / scale;
  }
  const auto half = static_cast<std::size_t>(std::lround(0.5 * smoothing / frame_time));
  return half > 0 ? MovingMean(body, half) : body;
}

std::vector<double> PauseCurve(const std::vector<double>& body_speed, double frame_time,
                               double level, double pulse) {
  const std::size_t n = body_speed.size();
  std::vector<double> curve(n, 0.0);
  if (n < 2) return curve;
  const auto half = static_cast<std::size_t>(std::max(1L, std::lround(0.5 * level / frame_time)));
  const std::vector<double> mean = MovingMean(body_speed, half);
  std::vector<double> sorted = body_speed;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n / 2),
                   sorted.end());
  const double median = sorted[n / 2];
  const double sigma = std::max(pulse / frame_time, 1.0);
  const auto reach = static_cast<std::size_t>(std::ceil(3 * sigma));
  for (std::size_t i = 0; i < n;) {
    // A run of equal speeds, and whether it is lower than both its neighbours.
    std::size_t j = i;
    while (j + 1 < n && body_speed[j + 1] == body_speed[i]) ++j;
    const bool minimum = (i == 0 || body_speed[i - 1] > body_speed[i]) &&
                         (j + 1 == n || body_speed[j + 1] > body_speed[i]);
    const std::size_t centre = (i + j) / 2;
    const double floor = std::max(mean[centre], median);
    const double depth = floor > 0 ? std::max(0.0, 1.0 - body_speed[centre] / floor) : 0.0;
    if (minimum && depth > 0) {
      const std::size_t from = centre > reach ? centre - reach : 0;
      for (std::size_t k = from; k < n && k <= centre + reach; ++k) {
        const double u = (static_cast<double>(k) - static_cast<double>(centre)) / sigma;
        curve[k] = std::max(curve[k], depth * std::exp(-0.5 * u * u));
      }
    }
    i = j + 1;
  }
  return curve;
}

Result<Beats> TrackMotionBeats(const std::vector<std::vector<double>>& speeds, double frame_time,
                               const MotionBeatOptions& o) {
  if (!(o.min_bpm > 0 && o.min_bpm < o.max_bpm && o.preferred_bpm > 0))
    return Error{"motion beats", "need 0 < min BPM < max BPM and a preferred BPM above 0"};
  if (!(frame_time > 0) || speeds.empty() || speeds.front().empty())
    return Error{"motion", "has no frames"};
  const std::size_t frames = speeds.front().size();
  const double duration = frame_time * static_cast<double>(frames - 1);
  const double slowest = 60.0 / o.min_bpm;
  if (duration < 4 * slowest)
    return Error{"motion",
                 "is " + std::to_string(duration) +
                     " s long; its rhythm needs at least four of the slowest intervals (" +
                     std::to_string(4 * slowest) + " s)"};
  Beats out;
  out.hop = frame_time;
  out.onset = PauseCurve(BodySpeed(speeds, frame_time, o.smoothing), frame_time, o.level, o.pulse);
  // Jitter's minima are not pauses: the speed has to dip by a tenth somewhere.
  if (!(*std::max_element(out.onset.begin(), out.onset.end()) >= 0.1))
    return Error{"motion", "never slows down: no pause to find a rhythm in"};

  // Windows of the comb filter: overlapping by half, the last one ending with the motion.
  const std::size_t length = std::min(
      frames,
      std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(o.window / frame_time))));
  std::vector<double> hann(length);
  for (std::size_t i = 0; i < length; ++i)
    hann[i] = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * (static_cast<double>(i) + 0.5) /
                                   static_cast<double>(length));
  std::vector<std::size_t> starts;
  for (std::size_t s = 0; s + length <= frames; s += std::max<std::size_t>(1, length / 2))
    starts.push_back(s);
  if (starts.back() + length < frames) starts.push_back(frames - length);

  // The tempo: the strongest repetition on a 0.5 BPM grid, weighted towards the preferred tempo
  // so that half and double tempi lose to it, refined by a parabola through its neighbours.
  constexpr double kStep = 0.5;
  std::vector<double> score;
  for (double bpm = o.min_bpm; bpm <= o.max_bpm + 1e-9; bpm += kStep) {
    const double octaves = std::log2(bpm / o.preferred_bpm);
    score.push_back(CombStrength(out.onset, starts, hann, bpm, frame_time) *
                    std::exp(-0.5 * octaves * octaves));
  }
  const auto best =
      static_cast<std::size_t>(std::max_element(score.begin(), score.end()) - score.begin());
  double bpm = o.min_bpm + kStep * static_cast<double>(best);
  if (best > 0 && best + 1 < score.size()) {
    const double a = score[best - 1], b = score[best], c = score[best + 1];
    const double denom = a - 2 * b + c;
    if (denom < 0) bpm += kStep * 0.5 * (a - c) / denom;
  }
  out.interval = 60.0 / bpm;
  out.bpm = bpm;

  // The beats: locked to the pauses, each found where the last one predicts it.
  out.times = FollowBeats(out.onset, frame_time, out.interval / frame_time, 0.0, o.search);
  return out;
}

}  // namespace odori::observe
