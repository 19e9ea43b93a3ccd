#pragma once

#include <vector>

#include "common/result.h"

namespace odori::motion {

/// Keypose times on a steady tempo: keypose k at start + k * beats_per_step * 60 / bpm, where
/// start is the first keypose's time. Error for a tempo outside 1..400 BPM or a non-positive
/// beats_per_step.
Result<std::vector<double>> RetimeToTempo(const std::vector<double>& times, double bpm,
                                          double beats_per_step = 1.0);

/// Keypose times on given beats (s, increasing): keypose k on beat first_beat + k *
/// beats_per_step. Error naming the beat that does not increase, or when there are too few
/// beats for the keyposes.
Result<std::vector<double>> RetimeToBeats(const std::vector<double>& times,
                                          const std::vector<double>& beats, int beats_per_step = 1,
                                          int first_beat = 0);

}  // namespace odori::motion
