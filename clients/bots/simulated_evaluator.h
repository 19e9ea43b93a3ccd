#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace odori::bots {

/// Where each element of a space lies: its joint values scaled to [0, 1] by their domains.
struct ElementCoordinates {
  std::vector<std::vector<std::int64_t>> limbs;  ///< each limb's elements (ids)
  std::unordered_map<std::int64_t, std::vector<double>> at;
  /// The elements learned from dancers (the basic ones the retention criterion looks for).
  std::unordered_set<std::int64_t> learned;
};

/// What a simulated panel holds "good" on each criterion (the pseudo-IEC user of the
/// interactive-evolution literature); a posture's true score is the mean over its limbs of how
/// much the taste likes that limb's element. Without coordinates the liking is a hidden
/// preference in [0, 1) per (criterion, limb, element). With them it is smooth in the joint
/// values, so that similar postures score alike, as they do for people. What the taste looks for
/// on a limb is
///  - on criterion 0 (the paper's basic feature retention), the limb's learned elements, when
///    the coordinates say which they are: a dancer's own moves keep its features;
///  - otherwise a hidden ideal element of the limb, an imagined one where there are any;
/// and an element's liking is the cube of the share of the limb's elements that lie at least as
/// far from it (RMS distance over the joints). So the panel uses the whole scale over what the space
/// can show, as people grade what they see against what they have seen; it is discriminating,
/// the median element scoring 1/8 and only the best tenth above 0.7; and a posture scores
/// better as it comes closer to what the taste likes, however far it starts. Deterministic by
/// seed.
class Taste {
 public:
  /// Criteria from this one on keep the hidden per-element preference.
  static constexpr std::size_t kSmoothCriteria = 4;

  explicit Taste(std::uint64_t seed, std::shared_ptr<const ElementCoordinates> coordinates = {});
  /// The true score in [0, 1) of a posture given by its element per limb.
  [[nodiscard]] double True(std::size_t criterion, const std::vector<std::int64_t>& elements) const;
  /// How much the taste likes one limb's element on a criterion, in [0, 1).
  [[nodiscard]] double Liking(std::size_t criterion, std::size_t limb, std::int64_t element) const;
  [[nodiscard]] const std::shared_ptr<const ElementCoordinates>& coordinates() const {
    return coordinates_;
  }

 private:
  using Likings = std::vector<std::vector<std::unordered_map<std::int64_t, double>>>;

  /// Where what the taste likes on a limb lies: the learned elements (retention) or the ideal.
  [[nodiscard]] std::vector<const std::vector<double>*> LookedFor(std::size_t criterion,
                                                                 std::size_t limb) const;
  /// The squared RMS distance from `at` to the nearest of `targets` (none of its length: none).
  [[nodiscard]] static std::optional<double> SquaredDistance(
      const std::vector<const std::vector<double>*>& targets, const std::vector<double>& at);

  std::uint64_t seed_;
  std::shared_ptr<const ElementCoordinates> coordinates_;
  /// With coordinates: each element's liking per criterion and limb (shared by copies).
  std::shared_ptr<const Likings> likings_;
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
  /// A routine: it likes the postures danced on average (one noisy score for the whole).
  int ScoreRoutine(std::size_t criterion, int min, int max,
                   const std::vector<std::vector<std::int64_t>>& postures);
  [[nodiscard]] int rated() const { return rated_; }
  [[nodiscard]] const EvaluatorProfile& profile() const { return profile_; }

 private:
  double Normal();

  Taste panel_, own_;
  EvaluatorProfile profile_;
  std::mt19937_64 random_;
  int rated_ = 0;
};

/// The taste a panel seeded with `seed` shares.
Taste PanelTaste(std::uint64_t seed, std::shared_ptr<const ElementCoordinates> coordinates = {});

/// A panel of `count` evaluators whose biases spread evenly over [-spread, spread], seeded from
/// `seed`, sharing one taste (smooth over `coordinates` when given).
std::vector<SimulatedEvaluator> SimulatedPanel(
    int count, std::uint64_t seed, EvaluatorProfile base, double bias_spread,
    std::shared_ptr<const ElementCoordinates> coordinates = {});

}  // namespace odori::bots
