#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "server/observe/audio.h"

namespace odori::observe::testing {

/// Audio with the beat times it was made with.
struct Rhythm {
  Audio audio;
  std::vector<double> beats;
};

// A decaying tone burst added at time t.
inline void Burst(Audio* a, double t, double hz, double decay_s, double amplitude,
                  double length_s) {
  const auto start = static_cast<std::size_t>(t * a->rate);
  const auto n = static_cast<std::size_t>(length_s * a->rate);
  for (std::size_t i = 0; i < n && start + i < a->samples.size(); ++i) {
    const double s = static_cast<double>(i) / a->rate;
    a->samples[start + i] += static_cast<float>(amplitude * std::exp(-s / decay_s) *
                                                std::sin(2 * std::numbers::pi * hz * s));
  }
}

// Deterministic noise burst (a snare or hi-hat).
inline void Noise(Audio* a, double t, double decay_s, double amplitude, double length_s,
                  std::uint32_t seed) {
  const auto start = static_cast<std::size_t>(t * a->rate);
  const auto n = static_cast<std::size_t>(length_s * a->rate);
  std::uint32_t x = seed * 2654435761u + 1;
  for (std::size_t i = 0; i < n && start + i < a->samples.size(); ++i) {
    x = x * 1664525u + 1013904223u;
    const double white = static_cast<double>(x >> 8) / static_cast<double>(1u << 24) * 2 - 1;
    a->samples[start + i] +=
        static_cast<float>(amplitude * std::exp(-(i / double(a->rate)) / decay_s) * white);
  }
}

/// Clicks on every beat of a tempo that goes linearly from bpm_start to bpm_end, the first at
/// `first` s.
inline Rhythm Clicks(double bpm_start, double bpm_end, double seconds, int rate = 22050,
                     double first = 0.25) {
  Rhythm r;
  r.audio.rate = rate;
  r.audio.samples.assign(static_cast<std::size_t>(seconds * rate), 0.0f);
  for (double t = first; t < seconds - 0.1;) {
    r.beats.push_back(t);
    Burst(&r.audio, t, 1500.0, 0.01, 0.8, 0.05);
    const double bpm = bpm_start + (bpm_end - bpm_start) * t / seconds;
    t += 60.0 / bpm;
  }
  return r;
}

/// A small band whose tempo goes linearly from bpm_start to bpm_end: kick on every beat, snare
/// on 2 and 4, hi-hat on the eighths, a bass note on each bar, all mixed.
inline Rhythm DriftingBand(double bpm_start, double bpm_end, double seconds, int rate = 22050) {
  Rhythm r;
  r.audio.rate = rate;
  r.audio.samples.assign(static_cast<std::size_t>(seconds * rate), 0.0f);
  int k = 0;
  for (double t = 0.3, beat = 60.0 / bpm_start; t < seconds - 0.2; t += beat, ++k) {
    beat = 60.0 / (bpm_start + (bpm_end - bpm_start) * t / seconds);
    r.beats.push_back(t);
    Burst(&r.audio, t, 60.0, 0.08, 0.7, 0.3);                                             // kick
    if (k % 2 == 1) Noise(&r.audio, t, 0.05, 0.35, 0.15, static_cast<std::uint32_t>(k));  // snare
    Noise(&r.audio, t, 0.01, 0.1, 0.03, 1000u + static_cast<std::uint32_t>(k));           // hi-hat
    Noise(&r.audio, t + beat / 2, 0.01, 0.08, 0.03, 5000u + static_cast<std::uint32_t>(k));
    if (k % 4 == 0) Burst(&r.audio, t, 110.0 * (1 + (k / 4) % 3), 0.6, 0.25, beat * 3.5);  // bass
  }
  return r;
}

/// The band at a steady tempo.
inline Rhythm Band(double bpm, double seconds, int rate = 22050) {
  return DriftingBand(bpm, bpm, seconds, rate);
}

}  // namespace odori::observe::testing
