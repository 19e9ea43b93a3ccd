#pragma once

#include <span>

namespace odori::session {

/// A candidate's score on one criterion from the human panel.
struct PanelScore {
  double final = 0.0;   ///< the paper's rule: the mean after dropping the highest and the lowest
  int count = 0;        ///< scores received
  double mean = 0.0;    ///< plain mean of all of them
  double spread = 0.0;  ///< sample standard deviation of all of them (0 below two)
  int min = 0, max = 0;
};

/// Aggregates the scores (any order). With three or more, one highest and one lowest are
/// dropped and the rest averaged; below three the plain mean is the final score. Precondition:
/// at least one score.
PanelScore Aggregate(std::span<const int> scores);

}  // namespace odori::session
