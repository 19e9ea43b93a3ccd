#include "server/observe/beat_tracker.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <unsupported/Eigen/FFT>

namespace odori::observe {
namespace {

// Power spectrum of one Hann-windowed frame starting at `start` (zero past the end).
void FramePower(const Audio& audio, std::size_t start, const std::vector<float>& hann,
                Eigen::FFT<float>* fft, std::vector<float>* frame,
                std::vector<std::complex<float>>* spectrum, std::vector<float>* power) {
  for (std::size_t i = 0; i < hann.size(); ++i) {
    const std::size_t s = start + i;
    (*frame)[i] = s < audio.samples.size() ? audio.samples[s] * hann[i] : 0.0f;
  }
  fft->fwd(*spectrum, *frame);
  power->resize(spectrum->size());
  for (std::size_t f = 0; f < spectrum->size(); ++f) (*power)[f] = std::norm((*spectrum)[f]);
}

// Eq. 6-7 for frame t from the powers of frames t-1, t and t+1.
double OnsetTotal(const std::vector<float>& before, const std::vector<float>& now,
                  const std::vector<float>& after) {
  double total = 0.0;
  const std::size_t bins = now.size();
  for (std::size_t f = 0; f < bins; ++f) {
    float prev = before[f];
    if (f > 0) prev = std::max(prev, before[f - 1]);
    if (f + 1 < bins) prev = std::max(prev, before[f + 1]);
    if (std::min(now[f], after[f]) >= prev) total += std::max(now[f], after[f]) - prev;
  }
  return total;
}

// Index of the largest value of v in [from, to], or from when the range is empty.
std::size_t ArgMax(const std::vector<double>& v, std::ptrdiff_t from, std::ptrdiff_t to) {
  from = std::max<std::ptrdiff_t>(from, 0);
  to = std::min<std::ptrdiff_t>(to, static_cast<std::ptrdiff_t>(v.size()) - 1);
  std::size_t best = static_cast<std::size_t>(std::max<std::ptrdiff_t>(from, 0));
  for (std::ptrdiff_t i = from; i <= to; ++i)
    if (v[static_cast<std::size_t>(i)] > v[best]) best = static_cast<std::size_t>(i);
  return best;
}

}  // namespace

std::vector<double> FollowBeats(const std::vector<double>& novelty, double hop, double lag,
                                double latency, double search_share) {
  const std::size_t frames = novelty.size();
  if (frames == 0 || !(lag >= 1.0)) return {};
  // Phase: the offset whose pulse train of that interval collects the most novelty, over five
  // beats in the middle, where the average interval is closest to the local one when the tempo
  // drifts; then the strongest novelty within a quarter beat of it.
  const auto period = static_cast<std::size_t>(std::lround(lag));
  const double middle = std::max(0.0, static_cast<double>(frames) / 2 - 2.5 * lag);
  double best_sum = -1.0;
  double anchor = middle;
  for (std::size_t start = 0; start < period; ++start) {
    double sum = 0.0;
    for (int k = 0; k < 5; ++k) {
      const double t = middle + static_cast<double>(start) + k * lag;
      if (t < static_cast<double>(frames)) sum += novelty[static_cast<std::size_t>(t)];
    }
    if (sum > best_sum) {
      best_sum = sum;
      anchor = middle + static_cast<double>(start);
    }
  }
  anchor = static_cast<double>(
      ArgMax(novelty, std::lround(anchor - 0.25 * lag), std::lround(anchor + 0.25 * lag)));

  // Beats: from that anchor forwards, then backwards, each searched for around where the
  // previous one predicts it, the interval following the beats found.
  const double search = search_share * lag;
  auto track = [&](double direction, std::vector<double>* found_frames) {
    double interval = lag;
    double expected = anchor;
    double previous = -1.0;
    while (expected < static_cast<double>(frames) - 1 && expected > -search) {
      const std::size_t at =
          ArgMax(novelty, std::lround(std::max(0.0, expected - search)),
                 std::lround(expected + search));
      double found = novelty[at] > 0.05 ? static_cast<double>(at) : expected;
      // Always a beat on: never the previous one again, whatever the novelty.
      if (previous >= 0 && direction * (found - previous) < 0.5 * lag) found = expected;
      if (found < 0) break;
      if (previous >= 0)
        interval = std::clamp(0.8 * interval + 0.2 * std::abs(found - previous), 0.7 * lag,
                              1.3 * lag);
      found_frames->push_back(found);
      previous = found;
      expected = found + direction * interval;
    }
  };
  std::vector<double> forward, backward;
  track(1.0, &forward);
  track(-1.0, &backward);
  std::vector<double> beat_frames(backward.rbegin(), backward.rend());
  if (!beat_frames.empty()) beat_frames.pop_back();  // the anchor, in both passes
  beat_frames.insert(beat_frames.end(), forward.begin(), forward.end());
  std::vector<double> times;
  for (double f : beat_frames) times.push_back(std::max(0.0, f * hop + latency));
  return times;
}

Result<Beats> TrackBeats(const Audio& audio, const BeatOptions& o) {
  if (audio.rate <= 0 || audio.samples.empty()) return Error{"audio", "has no samples"};
  if (o.window < 256 || (o.window & (o.window - 1)) != 0)
    return Error{"beats.window", "must be a power of two of at least 256"};
  if (!(o.min_bpm > 0 && o.min_bpm < o.max_bpm)) return Error{"beats.bpm", "needs 0 < min < max"};
  const auto hop = static_cast<std::size_t>(std::max(1L, std::lround(o.hop * audio.rate)));
  const double frame_time = static_cast<double>(hop) / audio.rate;
  const std::size_t frames = audio.samples.size() / hop;
  const double slowest = 60.0 / o.min_bpm;
  if (audio.duration() < 4 * slowest)
    return Error{"audio", "is " + std::to_string(audio.duration()) +
                              " s long; beats need at least four of the slowest intervals (" +
                              std::to_string(4 * slowest) + " s)"};

  // D(t), streaming three power spectra at a time.
  std::vector<float> hann(static_cast<std::size_t>(o.window));
  for (std::size_t i = 0; i < hann.size(); ++i)
    hann[i] =
        static_cast<float>(0.5 - 0.5 * std::cos(2 * std::numbers::pi * i / (hann.size() - 1)));
  Eigen::FFT<float> fft;
  fft.SetFlag(Eigen::FFT<float>::HalfSpectrum);
  std::vector<float> frame(hann.size());
  std::vector<std::complex<float>> spectrum;
  std::vector<float> p0, p1, p2;
  Beats out;
  out.hop = frame_time;
  out.onset.assign(frames, 0.0);
  FramePower(audio, 0, hann, &fft, &frame, &spectrum, &p0);
  FramePower(audio, hop, hann, &fft, &frame, &spectrum, &p1);
  for (std::size_t t = 1; t + 1 < frames; ++t) {
    FramePower(audio, (t + 1) * hop, hann, &fft, &frame, &spectrum, &p2);
    out.onset[t] = OnsetTotal(p0, p1, p2);
    std::swap(p0, p1);
    std::swap(p1, p2);
  }
  const double peak = *std::max_element(out.onset.begin(), out.onset.end());
  if (!(peak > 0)) return Error{"audio", "has no onsets: no beat to find"};
  for (double& d : out.onset) d /= peak;

  // The average interval: the autocorrelation of D(t) (mean removed), weighted towards the
  // preferred tempo by a log-Gaussian so that half and double tempi lose to it.
  double mean = 0.0;
  for (double d : out.onset) mean += d;
  mean /= static_cast<double>(frames);
  const auto min_lag = static_cast<std::size_t>(std::floor(60.0 / o.max_bpm / frame_time));
  const auto max_lag = static_cast<std::size_t>(std::ceil(60.0 / o.min_bpm / frame_time));
  std::vector<double> score(max_lag + 2, 0.0);
  for (std::size_t lag = std::max<std::size_t>(min_lag, 1); lag <= max_lag + 1; ++lag) {
    double a = 0.0;
    for (std::size_t t = 0; t + lag < frames; ++t)
      a += (out.onset[t] - mean) * (out.onset[t + lag] - mean);
    const double bpm = 60.0 / (static_cast<double>(lag) * frame_time);
    const double octaves = std::log2(bpm / o.preferred_bpm);
    score[lag] = a / static_cast<double>(frames - lag) * std::exp(-0.5 * octaves * octaves);
  }
  const std::size_t best =
      ArgMax(score, static_cast<std::ptrdiff_t>(std::max<std::size_t>(min_lag, 1)),
             static_cast<std::ptrdiff_t>(max_lag));
  // Sub-frame interval from a parabola through the peak and its neighbours.
  double lag = static_cast<double>(best);
  if (best > 1 && best + 1 < score.size()) {
    const double a = score[best - 1], b = score[best], c = score[best + 1];
    const double denom = a - 2 * b + c;
    if (denom < 0) lag += 0.5 * (a - c) / denom;
  }
  out.interval = lag * frame_time;
  out.bpm = 60.0 / out.interval;

  // Frame t covers samples [t hop, t hop + window) under a Hann window: the power of a sound
  // rises fastest, and d(t) peaks, when it is a quarter of a window from the frame's end.
  const double latency = 0.75 * static_cast<double>(o.window) / audio.rate;
  out.times = FollowBeats(out.onset, frame_time, lag, latency, o.search);
  return out;
}

double BeatFMeasure(const std::vector<double>& detected, const std::vector<double>& reference,
                    double tolerance) {
  if (detected.empty() || reference.empty()) return 0.0;
  std::vector<bool> used(reference.size(), false);
  int hits = 0;
  for (double d : detected) {
    for (std::size_t r = 0; r < reference.size(); ++r) {
      if (!used[r] && std::abs(reference[r] - d) <= tolerance) {
        used[r] = true;
        ++hits;
        break;
      }
    }
  }
  const double precision = static_cast<double>(hits) / static_cast<double>(detected.size());
  const double recall = static_cast<double>(hits) / static_cast<double>(reference.size());
  return precision + recall > 0 ? 2 * precision * recall / (precision + recall) : 0.0;
}

}  // namespace odori::observe
