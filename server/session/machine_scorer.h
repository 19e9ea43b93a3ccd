#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "server/session/evolution.h"

namespace odori::session {

/// What a machine evaluator predicts for one candidate, per criterion (session order).
struct MachineEstimate {
  std::vector<double> mean;
  std::vector<double> spread;  ///< its uncertainty, in score units
};

/// The machine evaluator as a session sees it: it learns the panel's final scores of the
/// candidates humans scored, and predicts the others'. Implementations must be deterministic
/// (the same samples in the same order give the same predictions), so that replaying a
/// session's journal reproduces its routing.
class MachineScorer {
 public:
  /// What learning needs, taken from the samples by Prepare. Its Run, the slow part, touches
  /// nothing but the lesson itself, so it may run on another thread while the scorer is used.
  class Lesson {
   public:
    virtual ~Lesson() = default;
    virtual void Run() = 0;
  };

  virtual ~MachineScorer() = default;
  /// The start of learning from scratch from every sample so far: genomes[i] was given
  /// targets[i] (one final score per criterion) by the panel.
  [[nodiscard]] virtual std::unique_ptr<Lesson> Prepare(
      const std::vector<Genome>& genomes, const std::vector<std::vector<double>>& targets) = 0;
  /// Makes what a lesson of this scorer's, once run, has learned the scorer's own (the lesson
  /// is spent).
  virtual void Adopt(Lesson& lesson) = 0;
  /// Prepare, Run and Adopt in one.
  void Learn(const std::vector<Genome>& genomes, const std::vector<std::vector<double>>& targets) {
    const std::unique_ptr<Lesson> lesson = Prepare(genomes, targets);
    lesson->Run();
    Adopt(*lesson);
  }
  /// nullopt before it has learned anything.
  [[nodiscard]] virtual std::optional<MachineEstimate> Estimate(const Genome& genome) const = 0;
  /// What it has learned, as JSON, to save with the session's exports; empty before it has
  /// learned anything or when it cannot say.
  [[nodiscard]] virtual std::string ToJson() const { return {}; }
};

/// The settings of semi-interactive evolution.
struct MachineConfig {
  bool enabled = false;
  /// The machine scores candidates alone only once its agreement with the panel on held-out
  /// candidates (Krippendorff's alpha, interval, the lowest over criteria) reaches this.
  double threshold = 0.6;
  /// Humans are never given less than this share of a generation (and never fewer than two).
  double min_share = 0.2;
  /// Once the machine has learned, each generation is chosen from `pool` times as many genomes
  /// as evolution breeds: the elite, then those the machine rates highest counting its
  /// uncertainty in their favour (1: no choice, evolution's own). Cheap for humans, who see
  /// only the chosen ones.
  int pool = 1;
  /// Generations evolution breeds ahead on the machine's upper bounds alone before each one
  /// people see, each keeping the population the machine rates highest; the generation shown
  /// takes, in turn, the best bred ahead and the best of the first pool, and no genome people
  /// have scored already (0: the first pool only, as sessions journaled before this chose).
  int ahead = 0;
  /// How trust is earned. True: the machine scores alone once it agrees with the panel's final
  /// scores at least as well as a typical panel member agrees with the others, with confidence
  /// (machine_trust.h), and people then audit `min_share` of each generation, half its least
  /// certain and half drawn at random. False (sessions journaled before): once its alpha with
  /// the panel reaches `threshold`, people given its best and its least certain.
  bool trust_like_a_rater = false;
  /// What a panel that cannot tell the candidates apart (`panel_indistinct`) changes. True
  /// (`"indistinct": "vary"`): the next generation is smaller and more varied (`varied`)
  /// until the panel tells them apart again (breeding.h). False (sessions journaled before):
  /// nothing.
  bool vary_when_indistinct = false;
  /// With `vary_when_indistinct`, whether trust also needs the machine's own agreement to
  /// reach the indistinct level (`"indistinct": "vary_and_floor"`, TrustRule::distinct_floor).
  bool distinct_floor = false;
  /// With `trust_like_a_rater`, trust is judged on the held-out candidates of the newest
  /// generations that hold at least this many together (0, sessions journaled before: of the
  /// last six generations, however few).
  int trust_items = 0;
  /// Whether the elite kept into a generation bred ahead are the genomes people scored highest
  /// in the whole session (true, `"elite": "people"`) or the best of the generation just scored
  /// as fitness has it, the machine's scores among them (false: sessions journaled before).
  bool elite_by_people = false;
  /// With `trust_like_a_rater`, whether the machine is judged on fitness (true, `"trust_on":
  /// "fitness"`) or on every criterion alone (false: sessions journaled before); see
  /// TrustRule::on_fitness.
  bool trust_on_fitness = false;
  /// With `vary_when_indistinct`, whether the first bred generation is varied as well (true,
  /// `"vary_first": true`): the panel has yet to show it can tell bred candidates apart, and
  /// the machine, having learned from one generation, has the most to learn from contrast
  /// (false: sessions journaled before).
  bool vary_first = false;
  /// With `vary_when_indistinct`, whether a varied generation the machine is trusted with is
  /// bred as large as any (true, `"full_when_trusted": true`): people audit the same few of
  /// it however many it has (false: sessions journaled before, half as large).
  bool full_when_trusted = false;
  /// With `vary_when_indistinct`, the far children of a varied generation each take an element
  /// from anywhere in one limb and are the highest upper bounds, kept apart from each other, of
  /// this many times as many bred (0, sessions journaled before: as bred, among the nearest).
  int screen = 0;
  /// A generation's end waits for SessionEngine::MachineLearned, so that the server can train
  /// the machine away from its own thread (sessions journaled before that learned at once).
  bool wait_for_learning = false;
};

/// What the machine did in one generation.
struct MachineGeneration {
  int generation = 0;
  bool trusted = false;  ///< whether the machine scored candidates alone in it
  double share = 1.0;    ///< share of the candidates given to humans
  int human = 0;         ///< candidates humans scored
  int machine = 0;       ///< candidates the machine scored alone
  /// Measured at its end on the human-scored candidates the machine had not learned from
  /// (`held_out` of them in this generation):
  /// alpha between the panel's final scores and its own, over the held-out candidates of this
  /// and the two generations before (the agreement that routes the next generation) ...
  std::optional<double> agreement;
  /// ... and its root-mean-square error against the panel's final scores, this generation's.
  std::optional<double> rmse;
  int held_out = 0;
  /// With `trust_like_a_rater`, the rule's measures on the items pooled over the last few
  /// generations (`pooled` of them): the typical member's agreement with the rest of the
  /// panel (the machine's is `agreement`), the confidence that the machine is at least
  /// typical, and whether the panel itself could tell these candidates apart.
  std::optional<double> typical_rater;
  double confidence = 0.0;
  int pooled = 0;
  bool panel_indistinct = false;
  /// With `trust_on_fitness`, the machine's agreement and the typical member's on fitness,
  /// which trust is judged by (`agreement` and `typical_rater` stay the lowest over criteria).
  std::optional<double> fitness_agreement;
  std::optional<double> fitness_typical_rater;
  /// With `vary_when_indistinct`: bred smaller and more varied, the panel having been
  /// indistinct at the generation before's end.
  bool varied = false;
};

}  // namespace odori::session
