#pragma once

#include <map>
#include <string>
#include <vector>

#include "protocol/messages.h"
#include "server/session/candidates.h"
#include "server/session/evolution.h"
#include "server/session/random.h"
#include "server/session/score_sheet.h"

namespace odori::session {

/// What the hidden items say about one evaluator (whole session).
struct EvaluatorChecks {
  int reference_shown = 0;         ///< hidden references scored
  int reference_low = 0;           ///< of which scored below the middle of the retention scale
  int repeats = 0;                 ///< repeats scored
  double repeat_difference = 0.0;  ///< mean |repeat - first score| over criteria and repeats
  /// Screening rules the evaluator trips, for the operator to judge (never applied silently).
  std::vector<std::string> flags;
};

/// A hidden item given to one evaluator: the reference, or a repeat of `original`.
struct HiddenItem {
  std::string evaluator;
  Genome genome;
  int generation = 0;
  std::string original;  ///< empty for the reference
};

/// The items a session hides among each evaluator's candidates to see how it scores: the base
/// posture as a reference (which should score high on retention) and repeats of candidates it
/// scored before. Their scores never count towards fitness; ChecksOf says what they show.
class HiddenItems {
 public:
  /// A new generation: its hidden items are numbered from its candidates on.
  void BeginGeneration() { made_ = 0; }
  /// Hides the evaluator's items of `generation` at random places in its `order`: `reference`
  /// (unless null), then up to `repeats` of the candidates it scored in earlier generations
  /// (from `scores`, their genomes from `history`). Each is numbered on from the generation's
  /// `candidates` and the items hidden before it, so that nothing tells them apart.
  void HideIn(std::vector<std::string>* order, const std::string& evaluator, int generation,
              std::size_t candidates, const Genome* reference, int repeats,
              const ScoreSheet& scores, const GenerationHistory& history, Random* random);
  /// The hidden item a candidate id names, of any generation; null if it names none.
  [[nodiscard]] const HiddenItem* Find(const std::string& candidate) const {
    auto it = items_.find(candidate);
    return it == items_.end() ? nullptr : &it->second;
  }
  /// The hidden-item statistics and screening flags of one evaluator, from its `scores` on the
  /// session's `criteria` (retention is the paper's criterion of that name, else the first).
  [[nodiscard]] EvaluatorChecks ChecksOf(const std::string& evaluator, const ScoreSheet& scores,
                                         const std::vector<protocol::Criterion>& criteria) const;

 private:
  std::map<std::string, HiddenItem> items_;  ///< every hidden item of the session, by id
  int made_ = 0;                             ///< hidden items made this generation
};

}  // namespace odori::session
