#pragma once

#include <optional>
#include <string>
#include <vector>

#include "server/session/panel_agreement.h"
#include "server/session/session_engine.h"
#include "server/session/session_journal.h"

namespace odori::session {

/// Every raw score of a session as CSV: one row per score with one column per criterion, the
/// evaluator's id and name, the comment (quoted as RFC 4180 wants), and when it was stored. A
/// text cell that starts with `=`, `+`, `-`, `@`, a tab or a carriage return is written as
/// `"'..."` so that spreadsheets read it as text, never as a formula (and one that starts with
/// an apostrophe gets another, so that dropping a leading apostrophe restores every cell).
std::string ScoresCsv(const std::vector<protocol::Criterion>& criteria,
                      const std::vector<RawScore>& scores,
                      const std::vector<Invitation>& invitations);

/// The per-session report as JSON: configuration, phase, and for every finished generation each
/// candidate's elements, per-criterion final score (trimmed mean), count and spread, and fitness.
std::string ReportJson(const StoredSession& stored, const SessionEngine& engine);

/// The paper's per-limb report: over every finished candidate whose element on an evolving
/// limb is an imagined (new) one, the mean final score per criterion of those the panel scored,
/// with how many candidates and human ratings that rests on (and how many the machine scored).
struct LimbScores {
  std::string limb, title;
  int candidates = 0;     ///< panel-scored candidates with a new element on this limb
  int human_ratings = 0;  ///< the ratings behind them
  int machine_candidates = 0;
  std::vector<double> mean;  ///< per criterion, session order (empty without candidates)
};
std::vector<LimbScores> NewElementScores(const SessionEngine& engine);

/// The chart's data in the style of the paper's Figures 12-13: for each criterion, the final
/// score of every candidate, candidates numbered across generations in creation order.
struct CriterionSeries {
  std::string criterion;
  std::vector<double> x, y;
};
std::vector<CriterionSeries> ScoreSeries(const SessionEngine& engine);

/// The panel's agreement on one table of ratings: Krippendorff's alpha, interval and ordinal,
/// and ICC(2,1) / ICC(2,k) over the candidates every evaluator scored; nullopt while undefined.
struct AgreementStatistics {
  std::optional<double> alpha, alpha_ordinal, icc_single, icc_average;
  std::size_t icc_candidates = 0;
};
AgreementStatistics AgreementOf(const RatingTable& ratings);

/// Every generation's ratings of one criterion as one table (for the whole session's agreement).
RatingTable SessionRatings(const SessionEngine& engine, std::size_t criterion);

}  // namespace odori::session
