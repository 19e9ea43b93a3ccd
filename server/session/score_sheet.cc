#include "server/session/score_sheet.h"

#include <algorithm>

namespace odori::session {
namespace {

// A checked score as the sheet keeps it (a first score's `revises` is empty).
StoredScore Kept(const std::string& evaluator, const protocol::ScoreSubmit& score, int generation) {
  return {evaluator,     score.candidate, score.score_id, score.scores,
          score.comment, generation,      score.revises,  {}};
}

}  // namespace

std::string ScoreSheet::PairKey(const std::string& evaluator, const std::string& candidate) {
  std::string key;
  key.reserve(evaluator.size() + candidate.size() + 1);
  key += evaluator;
  key += '\x1f';  // not allowed in either id
  key += candidate;
  return key;
}

std::size_t ScoreSheet::ScoresBy(const std::string& evaluator) const {
  return static_cast<std::size_t>(std::count_if(scores_.begin(), scores_.end(), [&](const auto& s) {
    return s.second.evaluator == evaluator;
  }));
}

void ScoreSheet::BeginGeneration() {
  scored_.clear();
  done_.clear();
  unscored_ = 0;
}

std::size_t ScoreSheet::Record(std::string pair, const std::string& evaluator,
                               const protocol::ScoreSubmit& score, int generation) {
  std::string key = PairKey(evaluator, score.score_id);
  scores_.emplace(key, Kept(evaluator, score, generation));
  scored_.emplace(std::move(pair), std::move(key));
  --unscored_;
  return ++done_[evaluator];
}

void ScoreSheet::Revise(const std::string& pair, const std::string& evaluator,
                        const protocol::ScoreSubmit& score, int generation) {
  std::string key = PairKey(evaluator, score.score_id);
  std::string& current = scored_.at(pair);
  auto old = scores_.extract(current);
  old.mapped().superseded_by = score.score_id;
  superseded_.insert(std::move(old));
  scores_.emplace(key, Kept(evaluator, score, generation));
  current = std::move(key);
}

RatingTable ScoreSheet::Ratings(int generation, const std::string& criterion,
                                const std::vector<std::string>& rows,
                                const std::vector<std::string>& columns) const {
  std::unordered_map<std::string, std::size_t> row_of, column_of;
  for (std::size_t i = 0; i < rows.size(); ++i) row_of[rows[i]] = i;
  for (std::size_t i = 0; i < columns.size(); ++i) column_of[columns[i]] = i;
  RatingTable table(rows.size(), std::vector<std::optional<double>>(columns.size()));
  for (const auto& [score_id, s] : scores_) {
    if (s.generation != generation) continue;
    auto row = row_of.find(s.candidate);
    auto column = column_of.find(s.evaluator);
    if (row == row_of.end() || column == column_of.end()) continue;
    for (const auto& [name, value] : s.scores)
      if (name == criterion) table[row->second][column->second] = value;
  }
  return table;
}

}  // namespace odori::session
