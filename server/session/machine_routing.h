#pragma once

#include <cstddef>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "protocol/messages.h"
#include "server/session/candidates.h"
#include "server/session/machine_scorer.h"
#include "server/session/machine_trust.h"
#include "server/session/panel_score.h"

namespace odori::session {

/// The machine evaluator's part in a semi-interactive session: what it predicts of each new
/// generation, which candidates it scores alone once it agrees with the panel (the rest go to
/// people), how well it predicted what people then scored, and the samples it learns from.
/// Deterministic: the same generations and scores give the same routing.
class MachineRouting {
 public:
  /// `scorer` is the session's own machine evaluator (not null); `config` its settings.
  MachineRouting(std::shared_ptr<MachineScorer> scorer, const MachineConfig& config);

  /// A new generation's candidates (id, genome): predicts each and, once the machine's
  /// agreement with the panel reaches the threshold and it can predict every candidate, has it
  /// score alone all but a share of them: people are given half of that share from its best
  /// guesses and half from those it is least sure of (at least two). Logged in log().
  void Route(int generation, const std::vector<std::pair<std::string, Genome>>& candidates);
  /// The current generation's candidates the machine scores alone.
  [[nodiscard]] const std::set<std::string>& scored_alone() const { return alone_; }
  [[nodiscard]] bool ScoresAlone(const std::string& candidate) const {
    return alone_.count(candidate) > 0;
  }
  /// Its prediction of a current candidate; null when it could not make one.
  [[nodiscard]] const MachineEstimate* EstimateOf(const std::string& candidate) const;
  /// A candidate it scores alone, scored as a panel would: each criterion's final is its
  /// prediction held within the criterion's range, the spread its uncertainty (count 0).
  [[nodiscard]] std::vector<PanelScore> ScoresOf(
      const std::string& candidate, const std::vector<protocol::Criterion>& criteria) const;

  /// Each panel member's own rating of a candidate, by criterion, then by member (in the
  /// panel's joining order; nullopt where they gave none).
  using MembersRatings = std::map<std::string, std::vector<std::vector<std::optional<double>>>>;

  /// At a generation's end (`results`, on `criteria` criteria; `members` the ratings behind
  /// them): measures the machine on the held-out human scores (into the generation's log()
  /// entry) and judges its trust for the next generation, then keeps every human score as a
  /// sample (a genome scored again keeps its latest panel score).
  void MeasureAndKeepSamples(const std::vector<CandidateResult>& results, std::size_t criteria,
                             const MembersRatings& members = {});
  /// How many genomes it has samples of; it learns from two on.
  [[nodiscard]] std::size_t samples() const { return sample_genomes_.size(); }
  /// Whether people's score of the genome is among the samples.
  [[nodiscard]] bool HasSample(const Genome& genome) const { return learned_.count(genome) > 0; }
  /// The `count` genomes people scored highest (their latest panel score, the mean over
  /// criteria), best first; equal scores keep the one scored first first.
  [[nodiscard]] std::vector<Genome> BestScoredByPeople(std::size_t count) const;

  /// Every sample so far, prepared for the machine to learn (Run it anywhere, then Adopt it).
  [[nodiscard]] std::unique_ptr<MachineScorer::Lesson> LessonToLearn();
  /// Makes what a lesson of this machine's, once run, has learned its own.
  void Adopt(MachineScorer::Lesson& lesson) { scorer_->Adopt(lesson); }
  /// Learns every sample so far, here and now.
  void Learn() { scorer_->Learn(sample_genomes_, sample_targets_); }

  [[nodiscard]] const MachineScorer& scorer() const { return *scorer_; }
  [[nodiscard]] const MachineConfig& config() const { return config_; }
  /// What it did in every generation begun.
  [[nodiscard]] const std::vector<MachineGeneration>& log() const { return log_; }
  /// Its last measured agreement with the panel (nullopt before it could be measured).
  [[nodiscard]] std::optional<double> agreement() const { return agreement_; }
  /// Whether the next generation is to be bred more varied (and smaller, breeding.h says when):
  /// with `vary_when_indistinct`, the panel could not tell the pooled candidates apart, or,
  /// with `vary_first`, has yet to be measured on bred ones.
  [[nodiscard]] bool varying() const { return varying_; }
  /// Whether the next generation will be trusted to the machine (with `trust_like_a_rater`).
  [[nodiscard]] bool trusted_next() const { return config_.trust_like_a_rater && trusted_; }

 private:
  void KeepSamples(const std::vector<CandidateResult>& results);

  std::shared_ptr<MachineScorer> scorer_;
  MachineConfig config_;
  std::vector<MachineGeneration> log_;
  std::map<std::string, MachineEstimate> estimates_;  ///< this generation's, by candidate
  std::set<std::string> alone_;                       ///< this generation's, by the machine alone
  std::map<Genome, std::size_t> learned_;  ///< genome -> its sample (the latest panel score)
  std::vector<Genome> sample_genomes_;
  std::vector<std::vector<double>> sample_targets_;
  std::optional<double> agreement_;  ///< the machine's last measured agreement with the panel
  /// (panel, machine) final scores per criterion of each held-out candidate, for the last
  /// kAgreementGenerations generations.
  static constexpr std::size_t kAgreementGenerations = 3;
  std::deque<std::vector<std::vector<std::pair<double, double>>>> held_out_;
  /// With trust_like_a_rater: each held-out candidate's items per criterion, for the last
  /// kTrustGenerations generations (or, with `trust_items`, the newest that hold as many), and
  /// whether the machine is trusted now.
  static constexpr std::size_t kTrustGenerations = 6;
  std::deque<std::vector<std::vector<HeldOutItem>>> trust_items_;
  bool trusted_ = false;
  bool varying_ = false;
};

}  // namespace odori::session
