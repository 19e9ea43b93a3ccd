#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>
#include <vector>

#include "common/result.h"
#include "server/session/random.h"
#include "server/space/dance_space.h"

namespace odori::session {

/// A candidate posture: one element id per limb, in the space's limb order.
using Genome = std::vector<space::ElementId>;

/// Whether a genome may become a candidate (e.g. whether its posture can stand).
using CandidateScreen = std::function<bool(const Genome&)>;

/// A genome with its fitness (the final panel score, higher is better).
struct Scored {
  Genome genome;
  double fitness = 0.0;
};

/// Each element's nearest neighbours (NearestElements), worked out once: a space's limb can
/// have thousands of elements, and breeding asks for the same few hundred again and again.
/// Shared by copies of the settings, from any thread.
class NeighbourCache {
 public:
  [[nodiscard]] std::vector<space::ElementId> Of(const space::DanceSpace& space, int limb,
                                                 space::ElementId element, int count,
                                                 std::int64_t below_id);

 private:
  std::mutex mutex_;
  std::map<std::tuple<int, space::ElementId, int, std::int64_t>, std::vector<space::ElementId>>
      known_;
};

/// Plain interactive evolution of postures.
struct EvolutionSettings {
  std::vector<int> evolving;  ///< limb indices that change; the others keep the base posture's
  int population = 12;
  int elite = 1;           ///< best genomes copied unchanged into the next generation
  int tournament = 3;      ///< parents are the best of this many drawn at random
  double crossover = 0.8;  ///< chance that a child takes each evolving limb from either parent
  double mutation = 0.3;   ///< chance that a child's evolving limb is replaced by a neighbour
  int neighbours = 8;      ///< a mutation picks among this many nearest elements of the limb
  /// A mutation picks any of the limb's elements instead, however far (`neighbours` unused).
  bool anywhere = false;
  /// Only elements with ids below this take part (0: all): the space as it was when a session
  /// began, so that elements added later do not change what its seed gives.
  std::int64_t below_id = 0;
  /// Genomes it refuses are drawn again (empty: every genome may be a candidate).
  CandidateScreen admissible;
  /// Where mutation's neighbours are remembered (null: worked out each time). Only for one space.
  std::shared_ptr<NeighbourCache> neighbours_known;
};

/// Checks the settings against the space and the base posture, naming what is wrong: limbs out
/// of range or named twice, population below 2, elite not below population, tournament below 1,
/// probabilities outside [0, 1], a base posture without one element per limb, or an evolving
/// limb with no element it may take (a constrained limb takes learned elements only).
Result<void> ValidateSettings(const space::DanceSpace& space, const space::Posture& base,
                              const EvolutionSettings& settings);

/// Generation 0: the base posture first, then genomes whose evolving limbs take random elements
/// they may take (learned ones only on constrained limbs), distinct while the space allows.
/// Precondition: ValidateSettings succeeded.
std::vector<Genome> InitialPopulation(const space::DanceSpace& space, const space::Posture& base,
                                      const EvolutionSettings& settings, Random* random);

/// The next generation from a scored one: the elite copied, then children of tournament-selected
/// parents, crossover swapping limb elements between them, mutation replacing one evolving
/// limb's element by one of its nearest neighbours in the space. Distinct while the space allows.
/// Precondition: ValidateSettings succeeded and `scored` is not empty.
std::vector<Genome> NextGeneration(const space::DanceSpace& space,
                                   const std::vector<Scored>& scored,
                                   const EvolutionSettings& settings, Random* random);

/// The ids of the `count` elements nearest to `element` (Euclidean, space units) among those its
/// limb may take (learned only on a constrained limb; ids below `below_id` unless it is 0),
/// itself excluded, nearest first.
std::vector<space::ElementId> NearestElements(const space::DanceSpace& space, int limb,
                                              space::ElementId element, int count,
                                              std::int64_t below_id = 0);

/// A random permutation of 0..n-1 (the order one evaluator sees a generation in).
std::vector<std::size_t> ShuffledOrder(std::size_t n, Random* random);

}  // namespace odori::session
