#include "sim/motion/retime.h"

#include <cmath>
#include <string>

#include "common/text.h"

namespace odori::motion {

Result<std::vector<double>> RetimeToTempo(const std::vector<double>& times, double bpm,
                                          double beats_per_step) {
  if (!(bpm >= 1.0 && bpm <= 400.0))
    return Error{"tempo", FormatNumber(bpm) + " BPM is outside 1..400"};
  if (!(beats_per_step > 0) || !std::isfinite(beats_per_step))
    return Error{"beats per step", "must be > 0"};
  std::vector<double> out(times.size());
  const double start = times.empty() ? 0.0 : times.front();
  for (std::size_t k = 0; k < times.size(); ++k)
    out[k] = start + static_cast<double>(k) * beats_per_step * 60.0 / bpm;
  return out;
}

Result<std::vector<double>> RetimeToBeats(const std::vector<double>& times,
                                          const std::vector<double>& beats, int beats_per_step,
                                          int first_beat) {
  if (beats_per_step < 1) return Error{"beats per step", "must be >= 1"};
  if (first_beat < 0) return Error{"first beat", "must be >= 0"};
  for (std::size_t b = 0; b < beats.size(); ++b) {
    if (!std::isfinite(beats[b]) || beats[b] < 0)
      return Error{"beat " + std::to_string(b), "is not a time >= 0 s"};
    if (b > 0 && !(beats[b] > beats[b - 1]))
      return Error{"beat " + std::to_string(b), FormatNumber(beats[b]) + " s does not come after " +
                                                    FormatNumber(beats[b - 1]) + " s"};
  }
  std::vector<double> out(times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::size_t beat =
        static_cast<std::size_t>(first_beat) + k * static_cast<std::size_t>(beats_per_step);
    if (beat >= beats.size())
      return Error{"beats", std::to_string(times.size()) + " keyposes every " +
                                std::to_string(beats_per_step) + " beat(s) from beat " +
                                std::to_string(first_beat) + " need " + std::to_string(beat + 1) +
                                " beats, there are " + std::to_string(beats.size())};
    out[k] = beats[beat];
  }
  return out;
}

}  // namespace odori::motion
