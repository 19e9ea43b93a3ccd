#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "common/result.h"
#include "protocol/messages.h"
#include "server/session/candidates.h"
#include "server/session/evolution.h"
#include "server/session/hidden_items.h"
#include "server/session/machine_routing.h"
#include "server/session/machine_scorer.h"
#include "server/session/panel_agreement.h"
#include "server/session/panel_score.h"
#include "server/session/random.h"
#include "server/session/routine_rounds.h"
#include "server/session/score_sheet.h"
#include "server/space/dance_space.h"

namespace odori::session {

/// What an operator asks for when creating a session.
struct SessionConfig {
  std::vector<int> limbs;  ///< limb indices that evolve
  int population = 12;
  int generations = 5;
  std::uint64_t seed = 0;
  std::vector<protocol::Criterion> criteria;  ///< empty: the paper's two, 1-10
  int panel = 0;  ///< a generation completes only once this many evaluators have scored it all
  space::PostureId base = 0;  ///< the learned posture evolution starts from
  /// Elements with ids from this on are not used (0: all); a session records the space's next
  /// id when it is created, so that the space growing later does not change its replay.
  std::int64_t below_id = 0;
  /// Practice items offered to evaluators before the real ones (scores not sent or counted).
  int practice = 0;
  /// Candidates go through the balance screen given to Create (sessions journaled before it
  /// existed have none).
  bool balance_check = false;
  /// Each evaluator is also given, hidden among a generation's candidates, the base posture
  /// (which should score high on retention and low on innovation) ...
  bool reference = false;
  /// ... and this many candidates it scored in earlier generations again, to measure its
  /// consistency. These scores never count towards a candidate's fitness.
  int repeats = 0;
  /// Semi-interactive evolution: a machine evaluator learns the panel's scores and, once it
  /// agrees with the panel, scores part of each generation alone.
  MachineConfig machine;
  /// A routine session: candidates are routines of the space's scored postures (from the base
  /// posture), composed by Softmax over Sarsa values that the panel's scores feed; `limbs` and
  /// the evolution and machine settings do not apply.
  RoutineRoundsConfig routines;
};

/// A generation's trust measures, as `generation.completed` and `session.get` show them (sessions
/// with `trust_like_a_rater`): the rule's measures, and on fitness when it judges by fitness.
nlohmann::json TrustMeasuresJson(const MachineGeneration& m, const MachineConfig& config);

enum class Phase { kCreated, kRunning, kPaused, kClosed, kFinished };
std::string_view PhaseName(Phase phase);

/// A refused command: the protocol's error code and a message naming what is wrong.
struct Refusal {
  protocol::ErrorCode code = protocol::ErrorCode::kBadRequest;
  std::string message;
  std::string field;
};

/// Something that happened, to be journaled and sent: a name and its data as a JSON object.
/// `evaluator` is set when only that evaluator (and operators) should receive it.
struct SessionEvent {
  std::int64_t seq = 0;
  std::string name;
  std::string data_json;
  std::string evaluator;
};

/// A routine of a checked routine session danced in physics before anyone sees it.
struct RoutineCheck {
  std::string candidate;
  bool fell = false;
  double at = 0.0;     ///< seconds into the dance when it fell
  std::string reason;  ///< why it fell ("tilt", "height", "contact") or could not be danced
  /// How it fits its rhythm, when measured: the beat alignment score against its own keypose
  /// times and the fraction of foot contacts that slide. Reported beside the panel's scores,
  /// never part of fitness or of what the session does next.
  std::optional<double> beat_alignment;
  std::optional<double> foot_skating;
};

/// A checked routine's rhythm figures (see RoutineCheck).
struct RoutineRhythm {
  std::optional<double> beat_alignment;
  std::optional<double> foot_skating;
};

/// A scoring session as a deterministic state machine: commands in, events out. Everything it
/// does follows from its configuration, its seed and the commands in order, so a journal of the
/// commands replays it exactly (Digest() after each event checks that). No I/O here. It keeps
/// its scores in a ScoreSheet and its hidden items in HiddenItems; the next generation comes
/// from BreedNextGeneration (or a routine session's RoutineRounds), and a machine evaluator's
/// predictions and routing from MachineRouting.
class SessionEngine {
 public:
  /// Error naming the field for limbs, population, generations, criteria or base posture that
  /// the space or the evolution rules do not allow.
  /// `screen` decides which genomes may become candidates when config.balance_check is set
  /// (then it is required, and the base posture must pass it); it must be deterministic.
  /// `scorer` is the machine evaluator, required when config.machine is enabled; it is the
  /// session's own (it learns from this session only).
  static Result<SessionEngine> Create(std::string id, const space::DanceSpace& space,
                                      SessionConfig config, CandidateScreen screen = {},
                                      std::shared_ptr<MachineScorer> scorer = nullptr);

  // Commands. Each either changes the state and returns the events it caused, or changes
  // nothing and returns why not.
  std::variant<std::vector<SessionEvent>, Refusal> Start();
  std::variant<std::vector<SessionEvent>, Refusal> Pause();
  std::variant<std::vector<SessionEvent>, Refusal> Resume();
  std::variant<std::vector<SessionEvent>, Refusal> Close();
  /// An evaluator joins the panel; during a generation it is given that generation's candidates.
  std::variant<std::vector<SessionEvent>, Refusal> Join(const std::string& evaluator);
  /// The evaluator's invitation is revoked: it is given nothing more, and the generation in
  /// progress no longer waits for it. What it scored stays in the record; its scores of the
  /// generation in progress do not count (neither towards fitness nor agreement), those of
  /// generations already completed did and still do. An evaluator that never joined may be
  /// revoked too (it then cannot join).
  std::variant<std::vector<SessionEvent>, Refusal> Revoke(const std::string& evaluator);
  /// A score. score_ids are the evaluator's own (another evaluator may use the same). Resending
  /// the same score_id with the same content (in any later generation too) returns no events
  /// and is accepted (idempotent); other content under the evaluator's used score_id is a
  /// conflict. A score with `revises` replaces the evaluator's own latest score of the
  /// candidate in the generation under way (fitness, spread, agreement and the machine's
  /// lessons see only the latest version; the earlier ones stay in the record); once that
  /// generation has completed, it is refused with kGenerationClosed.
  std::variant<std::vector<SessionEvent>, Refusal> Score(const std::string& evaluator,
                                                         const protocol::ScoreSubmit& score);
  /// What dancing the current generation's unchecked routines in physics showed (a checked
  /// routine session only). A routine that fell is never shown: Sarsa learns the fall and a
  /// new routine takes its place, to be checked in turn (after three falls in one place the
  /// generation does without it). With routines.show_as_checked, a routine that stood is
  /// given to the panel at once: the first opens the generation (generation.started), the rest
  /// join it (generation.grown) and the generation cannot complete while any is unchecked;
  /// otherwise (sessions journaled before) the generation starts once every routine is checked.
  std::variant<std::vector<SessionEvent>, Refusal> RoutinesChecked(
      int generation, const std::vector<RoutineCheck>& checks);
  /// The machine evaluator has learned every human score up to the end of `generation` (a
  /// session whose machine config waits for learning): from `lesson`, a LessonToLearn() of
  /// this generation's that has been run, or, when it is null, by learning here and now (as
  /// replay does: learning is deterministic). Then the next generation begins.
  std::variant<std::vector<SessionEvent>, Refusal> MachineLearned(
      int generation, const std::shared_ptr<MachineScorer::Lesson>& lesson);

  [[nodiscard]] const std::string& id() const { return id_; }
  [[nodiscard]] Phase phase() const { return phase_; }
  [[nodiscard]] int generation() const { return generation_; }
  [[nodiscard]] std::int64_t last_seq() const { return seq_; }
  [[nodiscard]] const std::vector<protocol::Criterion>& criteria() const {
    return config_.criteria;
  }
  /// The current generation's candidates (id -> genome), in creation order.
  [[nodiscard]] const std::vector<std::pair<std::string, Genome>>& candidates() const {
    return candidates_;
  }
  /// The current generation's routines still to be danced in physics, in creation order
  /// (empty unless the session checks its routines); nobody sees the generation before.
  [[nodiscard]] std::vector<std::pair<std::string, Genome>> Unchecked() const;
  /// Whether the finished generation waits for the machine evaluator to learn its scores.
  [[nodiscard]] bool learning() const { return learning_; }
  /// While learning(): every human score so far, prepared for the machine to learn (Run it
  /// anywhere, then give it to MachineLearned); null otherwise.
  [[nodiscard]] std::unique_ptr<MachineScorer::Lesson> LessonToLearn();
  /// Whether a routine is kept from evaluators: not yet checked, or it fell.
  [[nodiscard]] bool Withheld(const std::string& candidate) const {
    return unchecked_.count(candidate) > 0 || fallen_.count(candidate) > 0;
  }
  /// How many routines of the session fell in physics (and were never shown).
  [[nodiscard]] std::size_t fallen() const { return fallen_.size(); }
  /// The rhythm figures of every routine that stood in physics, by candidate id.
  [[nodiscard]] const std::map<std::string, RoutineRhythm>& rhythms() const { return rhythms_; }
  /// The order an evaluator sees the current generation in (candidate ids), if it has one.
  [[nodiscard]] std::optional<std::vector<std::string>> OrderOf(const std::string& evaluator) const;
  /// Whether the evaluator has scored the candidate in the current generation.
  [[nodiscard]] bool HasScored(const std::string& evaluator, const std::string& candidate) const {
    return scores_.HasScored(ScoreSheet::PairKey(evaluator, candidate));
  }
  /// The latest version of the evaluator's score of a candidate of the current generation;
  /// null if it has none.
  [[nodiscard]] const StoredScore* ScoreOf(const std::string& evaluator,
                                           const std::string& candidate) const {
    return scores_.ScoreOf(ScoreSheet::PairKey(evaluator, candidate));
  }
  /// How many of the current generation's candidates the evaluator has scored.
  [[nodiscard]] std::size_t DoneBy(const std::string& evaluator) const {
    return scores_.DoneBy(evaluator);
  }
  /// Every score the evaluator has given in the session.
  [[nodiscard]] std::size_t ScoresBy(const std::string& evaluator) const {
    return scores_.ScoresBy(evaluator);
  }
  /// One generation's ratings on one criterion (by index): its candidates (rows, creation
  /// order) by the panel's evaluators (columns, joining order), for the panel's agreement.
  [[nodiscard]] RatingTable Ratings(int generation, std::size_t criterion) const;
  /// The genome behind any candidate id of the session: this or an earlier generation's, or a
  /// hidden reference or repeat given to an evaluator.
  [[nodiscard]] const Genome* GenomeOf(const std::string& candidate) const;
  /// The hidden-item statistics and screening flags of one evaluator.
  [[nodiscard]] EvaluatorChecks ChecksOf(const std::string& evaluator) const;
  /// What the machine evaluator did in every generation begun (empty without one).
  [[nodiscard]] const std::vector<MachineGeneration>& machine_log() const;
  /// Whether the machine evaluator scores the candidate of the current generation alone.
  [[nodiscard]] bool MachineScores(const std::string& candidate) const {
    return machine_ && machine_->ScoresAlone(candidate);
  }
  /// Revoked evaluators, each with the first generation whose scores of theirs do not count.
  [[nodiscard]] const std::map<std::string, int>& revoked() const { return revoked_; }
  /// Whether the evaluator's scores of `generation` count (false once it was revoked in it or
  /// before).
  [[nodiscard]] bool Counts(const std::string& evaluator, int generation) const {
    auto it = revoked_.find(evaluator);
    return it == revoked_.end() || generation < it->second;
  }
  /// The evaluators in the panel, in joining order (revoked ones included).
  [[nodiscard]] const std::vector<std::string>& panel() const { return panel_; }
  [[nodiscard]] const SessionConfig& config() const { return config_; }
  [[nodiscard]] const space::DanceSpace& space() const { return *space_; }
  /// The Sarsa values and postures of a routine session (null otherwise).
  [[nodiscard]] const RoutineRounds* routine_rounds() const {
    return rounds_ ? &*rounds_ : nullptr;
  }
  /// The machine evaluator of a semi-interactive session (null otherwise).
  [[nodiscard]] const MachineScorer* machine_scorer() const {
    return machine_ ? &machine_->scorer() : nullptr;
  }
  /// Every finished generation's results, best first within each.
  [[nodiscard]] const GenerationHistory& history() const { return history_; }
  /// A 64-bit digest of the state: its position (phase, generation, seq, random state, counts)
  /// and a running FNV-1a hash of every event and every score's values, kept as they happen so
  /// that taking it costs nothing however large the session grows.
  [[nodiscard]] std::uint64_t Digest() const;

 private:
  SessionEngine(std::string id, const space::DanceSpace& space, SessionConfig config,
                EvolutionSettings settings, space::Posture base);
  SessionEvent Emit(std::string name, std::string data_json, std::string evaluator = {});
  /// A checked routine session that shows each routine as soon as it stood.
  [[nodiscard]] bool ShowsAsChecked() const {
    return rounds_ && config_.routines.check && config_.routines.show_as_checked;
  }
  void Fold(std::string_view text);
  void BeginGeneration(std::vector<Genome> genomes, std::vector<SessionEvent>* events);
  /// The generation's candidates that stood go to the panel (all of them, but for routines
  /// still being checked when routines are shown as they are checked).
  void ShowGeneration(std::vector<SessionEvent>* events);
  /// Routines that stood since the generation opened join it: to every evaluator given it,
  /// after what it was given, in a random order of their own.
  void GrowGeneration(const std::vector<std::size_t>& ready, std::vector<SessionEvent>* events);
  /// A candidate as generation.started and generation.grown name it.
  [[nodiscard]] nlohmann::json CandidateJson(const std::string& candidate,
                                             const Genome& genome) const;
  void Assign(const std::string& evaluator, std::vector<SessionEvent>* events);
  void FinishGenerationIfComplete(std::vector<SessionEvent>* events);
  /// After a finished generation (scored as `scored`): the next one, or the session's end.
  void BeginNextOrFinish(const std::vector<Scored>& scored, std::vector<SessionEvent>* events);

  std::string id_;
  const space::DanceSpace* space_;
  SessionConfig config_;
  EvolutionSettings settings_;
  space::Posture base_;
  Random random_;
  Phase phase_ = Phase::kCreated;
  int generation_ = -1;
  std::int64_t seq_ = 0;
  std::vector<std::string> panel_;  ///< evaluators in joining order
  /// Revoked evaluator -> the first generation whose scores of theirs do not count.
  std::map<std::string, int> revoked_;
  std::vector<std::pair<std::string, Genome>> candidates_;
  std::map<std::string, std::vector<std::string>> orders_;  ///< evaluator -> candidate ids

  ScoreSheet scores_;  ///< every score of the session, and who has scored what this generation
  GenerationHistory history_;
  std::unordered_map<std::string, std::size_t> candidate_index_;  ///< this generation's
  HiddenItems hidden_;  ///< every hidden item of the session
  std::uint64_t history_hash_ = 0xcbf29ce484222325ull;
  /// Genomes the screen turned away since the last generation began (shared with the screen
  /// wrapper in settings_, so it survives the engine being moved).
  std::shared_ptr<int> rejected_ = std::make_shared<int>(0);

  // The machine evaluator (semi-interactive evolution), when the session has one.
  std::optional<MachineRouting> machine_;
  std::optional<RoutineRounds> rounds_;  ///< a routine session's Sarsa values
  // A checked routine session's routines of this generation awaiting physics, the falls of
  // each place in the generation, the next candidate number, and every routine that fell.
  std::set<std::string> unchecked_;
  std::map<std::string, int> falls_;
  std::size_t next_candidate_ = 0;
  std::map<std::string, Genome> fallen_;
  std::map<std::string, RoutineRhythm> rhythms_;  ///< reported only: never in the digest
  /// Whether the current generation has been shown (generation.started), and which of its
  /// candidates have been given to the panel so far.
  bool open_ = false;
  std::set<std::string> shown_;
  bool learning_ = false;  ///< the finished generation waits for MachineLearned ...
  std::vector<Scored> learning_scored_;  ///< ... and breeds the next one from these
};

}  // namespace odori::session
