#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "server/session/evolution.h"
#include "server/session/panel_score.h"

namespace odori::session {

/// A generation's n-th item ("g3c17"): candidates, their replacements and hidden items alike.
std::string CandidateId(int generation, std::size_t n);
/// The generation a candidate id names; nullopt for text that is not one.
std::optional<int> GenerationOfCandidate(std::string_view candidate);

/// One candidate's outcome in a finished generation.
struct CandidateResult {
  std::string candidate;
  Genome genome;
  std::vector<PanelScore> criteria;  ///< in the session's criteria order
  double fitness = 0.0;              ///< mean of the criteria's final scores
  /// Scored by the machine evaluator alone: each criterion's final is its prediction (count 0,
  /// spread its uncertainty).
  bool machine = false;
};

/// Every finished generation's results, best first within each.
using GenerationHistory = std::vector<std::vector<CandidateResult>>;

}  // namespace odori::session
