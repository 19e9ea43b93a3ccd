#pragma once

#include <optional>
#include <vector>

namespace odori::session {

/// How far apart two ratings are, for Krippendorff's alpha.
enum class AlphaMetric {
  kNominal,   ///< equal or not
  kOrdinal,   ///< by how many ratings lie between them
  kInterval,  ///< by their squared difference
};

/// Ratings of units (rows) by raters (columns); nullopt where a rater did not rate a unit.
using RatingTable = std::vector<std::vector<std::optional<double>>>;

/// Krippendorff's alpha, 1 - D_o / D_e, from the coincidence matrix of every pairable value
/// (units with at least two ratings), missing ratings allowed (Krippendorff, "Computing
/// Krippendorff's Alpha-Reliability", 2011). nullopt when nothing is pairable or every value is
/// the same (D_e = 0: agreement is undefined, not perfect).
std::optional<double> KrippendorffAlpha(const RatingTable& ratings, AlphaMetric metric);

/// Intraclass correlations of the two-way random-effects model (Shrout & Fleiss 1979, case 2):
/// every target (row) rated by every judge (column), judges a sample of possible judges.
struct TwoWayIcc {
  double single = 0.0;   ///< ICC(2,1): the reliability of one judge
  double average = 0.0;  ///< ICC(2,k): the reliability of the mean of the k judges
};

/// nullopt with fewer than two targets or judges, a row of another length, or no variance.
std::optional<TwoWayIcc> IntraclassCorrelation(const std::vector<std::vector<double>>& ratings);

/// ICC(2,1) and ICC(2,k) of a table with missing ratings: the judges are the raters who rated
/// anything, the targets the units every one of them rated (the complete rows); `targets` says
/// how many that was. nullopt as IntraclassCorrelation is.
struct CompleteRowsIcc {
  TwoWayIcc icc;
  std::size_t targets = 0;
  std::size_t judges = 0;
};
std::optional<CompleteRowsIcc> IntraclassCorrelationOfCompleteRows(const RatingTable& ratings);

}  // namespace odori::session
