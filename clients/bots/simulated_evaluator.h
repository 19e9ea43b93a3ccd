#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace odori::bots {

/// What a simulated panel holds "good" on each criterion: a hidden preference in [0, 1) for
/// every (criterion, limb, element), and a posture's true score is the mean over its limbs
/// (the pseudo-IEC user of the interactive-evolution literature). Deterministic by seed.
class Taste {
 public:
  explicit Taste(std::uint64_t seed) : seed_(seed) {}
  /// The true score in [0, 1) of a posture given by its element per limb.
  [[nodiscard]] double True(std::size_t criterion, const std::vector<std::int64_t>& elements) const;

 private:
  std::uint64_t seed_;
};

/// How one simulated evaluator departs from the panel's taste.
struct EvaluatorProfile {
  double agreement = 0.8;  ///< weight of the panel's taste against its own, in [0, 1]
  double bias = 0.0;       ///< added to every score, in units of the criterion's range
  double noise = 0.08;     ///< standard deviation of a score, in units of the range
  double fatigue = 0.002;  ///< the noise grows by this fraction with every rating
};

/// One simulated evaluator: scores a posture on a criterion as the panel's taste mixed with
/// its own, plus its bias and a noise that grows as it tires, rounded into the range.
class SimulatedEvaluator {
 public:
  SimulatedEvaluator(const Taste& panel, EvaluatorProfile profile, std::uint64_t seed);
  int Score(std::size_t criterion, int min, int max, const std::vector<std::int64_t>& elements);
  [[nodiscard]] int rated() const { return rated_; }
  [[nodiscard]] const EvaluatorProfile& profile() const { return profile_; }

 private:
  double Normal();

  Taste panel_, own_;
  EvaluatorProfile profile_;
  std::mt19937_64 random_;
  int rated_ = 0;
};

/// A panel of `count` evaluators whose biases spread evenly over [-spread, spread], seeded from
/// `seed`, sharing one taste.
std::vector<SimulatedEvaluator> SimulatedPanel(int count, std::uint64_t seed,
                                               EvaluatorProfile base, double bias_spread);

}  // namespace odori::bots
