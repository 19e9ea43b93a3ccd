#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "protocol/messages.h"
#include "server/session/panel_agreement.h"

namespace odori::session {

/// One score a session accepted, as it keeps it.
struct StoredScore {
  std::string evaluator, candidate, score_id;
  std::vector<std::pair<std::string, int>> scores;  ///< criterion name -> value
  std::string comment;
  int generation = 0;
  std::string revises;        ///< the score_id of the version this one replaced, if any
  std::string superseded_by;  ///< the score_id of the version that replaced this one, if any
};

/// Every score a session has accepted (by evaluator and score_id, whole session), and who has
/// scored what in the current generation: the one place a score is kept once the engine has
/// checked it. A score_id is its evaluator's own: two evaluators may use the same one. A score
/// revised within its generation is kept apart, superseded: everything that counts (all(), the
/// current generation's pairs, ratings) sees only each score's latest version.
class ScoreSheet {
 public:
  /// What names an (evaluator, candidate) pair of the current generation, and, the same way,
  /// an evaluator's score_id.
  static std::string PairKey(const std::string& evaluator, const std::string& candidate);

  /// The score the evaluator gave under `score_id` in any generation, its latest version or
  /// a superseded one; null if it gave none.
  [[nodiscard]] const StoredScore* Find(const std::string& evaluator,
                                        const std::string& score_id) const {
    const std::string key = PairKey(evaluator, score_id);
    if (auto it = scores_.find(key); it != scores_.end()) return &it->second;
    auto it = superseded_.find(key);
    return it == superseded_.end() ? nullptr : &it->second;
  }
  /// The current generation's score of a pair (PairKey); null if it has none.
  [[nodiscard]] const StoredScore* ScoreOf(const std::string& pair) const {
    auto it = scored_.find(pair);
    return it == scored_.end() ? nullptr : &scores_.at(it->second);
  }
  [[nodiscard]] bool HasScored(const std::string& pair) const { return scored_.count(pair) > 0; }
  /// How many of the current generation's candidates the evaluator has scored.
  [[nodiscard]] std::size_t DoneBy(const std::string& evaluator) const {
    auto it = done_.find(evaluator);
    return it == done_.end() ? 0 : it->second;
  }
  /// Every score the evaluator has given in the session.
  [[nodiscard]] std::size_t ScoresBy(const std::string& evaluator) const;
  /// Scores accepted in the whole session, each counted once however often it was revised.
  [[nodiscard]] std::size_t size() const { return scores_.size(); }
  /// Superseded versions of revised scores in the whole session.
  [[nodiscard]] std::size_t superseded() const { return superseded_.size(); }
  /// (evaluator, candidate) pairs of the current generation given and not yet scored.
  [[nodiscard]] std::size_t unscored() const { return unscored_; }
  /// Every accepted score's latest version by PairKey(evaluator, score_id), in no particular
  /// order.
  [[nodiscard]] const std::unordered_map<std::string, StoredScore>& all() const { return scores_; }

  /// A new generation: nothing given or scored in it yet.
  void BeginGeneration();
  /// `count` more pairs given to be scored.
  void Give(std::size_t count) { unscored_ += count; }
  /// `count` pairs given and not yet scored that nobody waits for any more (their evaluator's
  /// invitation was revoked). Precondition: at most unscored().
  void Release(std::size_t count) { unscored_ -= count; }
  /// Keeps a checked score of `pair` (PairKey, not yet scored) under the evaluator's unused
  /// score_id; returns how many of the generation's candidates its evaluator has now scored.
  std::size_t Record(std::string pair, const std::string& evaluator,
                     const protocol::ScoreSubmit& score, int generation);
  /// Keeps a checked revision of `pair` (PairKey, scored in this generation) under the
  /// evaluator's unused score_id: it becomes the pair's score, and the version it revises
  /// (score.revises, the pair's current score) is kept as superseded.
  void Revise(const std::string& pair, const std::string& evaluator,
              const protocol::ScoreSubmit& score, int generation);

  /// One generation's ratings on one criterion: `rows` (candidate ids) by `columns` (evaluator
  /// ids), empty where a pair has no score.
  [[nodiscard]] RatingTable Ratings(int generation, const std::string& criterion,
                                    const std::vector<std::string>& rows,
                                    const std::vector<std::string>& columns) const;

 private:
  /// PairKey(evaluator, score_id) -> score, whole session: latest versions ...
  std::unordered_map<std::string, StoredScore> scores_;
  /// ... and the versions revisions replaced
  std::unordered_map<std::string, StoredScore> superseded_;
  /// PairKey(evaluator, candidate) -> PairKey(evaluator, score_id), this generation
  std::unordered_map<std::string, std::string> scored_;
  std::map<std::string, std::size_t> done_;  ///< evaluator -> candidates scored, this generation
  std::size_t unscored_ = 0;
};

}  // namespace odori::session
