#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "common/result.h"
#include "server/learn/sarsa.h"
#include "server/session/evolution.h"
#include "server/session/random.h"
#include "server/space/dance_space.h"

namespace odori::session {

/// A routine session: its candidates are routines of the space's scored postures, composed by
/// Softmax over Sarsa values; the panel's scores of each round's routines become Sarsa rewards
/// from which the next round is composed.
struct RoutineRoundsConfig {
  bool enabled = false;
  int length = 6;           ///< Y: postures per routine, the base posture first
  double tau = 0.3;         ///< Softmax temperature: low follows Q greedily, high explores
  double alpha = 0.3;       ///< Sarsa learning rate
  double gamma = 0.9;       ///< Sarsa discount
  double step = 1.0;        ///< seconds from one posture to the next when danced
  double smoothness = 0.5;  ///< how much a large move costs in a step's reward
  /// Episodes learned from the postures' own scores before the first round, so that round 0
  /// already prefers the well-scored postures and smooth moves.
  int warmup = 200;
  /// Each routine is danced in physics before anyone sees it: one that falls is never shown,
  /// the move it fell in is worth -`fall_penalty` to Sarsa, and another is composed instead.
  bool check = false;
  double fall_penalty = 1.0;
  /// With `check`: each routine that stood is shown as soon as its check is in (the generation
  /// opens with the first and the rest join it), rather than the whole generation once every
  /// routine is checked; off for sessions journaled before it, which waited for all.
  bool show_as_checked = false;
  /// Taken off Q for a posture among the routine's last `repeat_window` (learn::RoutineSettings);
  /// 0 here, as sessions journaled before it were composed; the protocol's default is 1.
  double repeat_cost = 0.0;
  int repeat_window = 4;
  /// The sound file (of the server's music folder) the routines dance to, and the beat times
  /// (s) tracked in it when the session was created: posture i of a routine is danced on beat i
  /// (instead of `step` apart). Journaled with the beats, so that replay needs no file.
  std::string music{};
  std::vector<double> beats{};
};

/// The reward for moving from one scored posture to the next within a routine: the next
/// posture's aesthetic score scaled from 1-10 to [0, 1], less `smoothness` times the size of
/// the move (the RMS difference of their joint values scaled by their domains).
class PostureMoves {
 public:
  /// Every posture in `postures` must be in the space.
  PostureMoves(const space::DanceSpace& space, std::span<const space::PostureId> postures,
               double smoothness);
  [[nodiscard]] double Reward(space::PostureId from, space::PostureId to) const;
  /// The move's size: the RMS difference of the two postures' joint values scaled by their
  /// domains (0 for a posture it does not know).
  [[nodiscard]] double MoveSize(space::PostureId from, space::PostureId to) const;

 private:
  std::map<space::PostureId, std::vector<double>> where_;
  std::map<space::PostureId, double> score_;
  double smoothness_;
};

/// A composed routine as the space keeps it: its postures `step` seconds apart, the first at
/// `step`.
space::Routine DancedRoutine(const Genome& postures, double step, std::string name);

/// A time `at` s into a routine danced with posture i on `beats[i]` (relative to the first),
/// moved onto the step grid (posture i at `step` * i) at the same point between the same two
/// postures; past the last posture, the time after it is kept.
double OnStepGrid(double at, const std::vector<double>& beats, std::size_t postures, double step);

/// Sarsa values over the scored postures and the routines they compose.
class RoutineRounds {
 public:
  /// The postures to compose from: those of the space with an aesthetic score (finished
  /// sessions leave their best), ids below `below_id` unless it is 0, the base excluded; error
  /// naming `routines` when there are fewer than two, or a setting out of its range.
  static Result<RoutineRounds> Create(const space::DanceSpace& space, const space::Posture& base,
                                      const RoutineRoundsConfig& config, std::int64_t below_id,
                                      std::uint64_t seed);

  /// `count` routines from the base posture, each next posture chosen by Softmax over Q;
  /// distinct while a few draws allow. A routine is a genome of posture ids.
  std::vector<Genome> Compose(int count, Random* random) const;
  /// One routine, unlike those in `avoid` while a few draws allow.
  Genome ComposeOne(const std::set<Genome>& avoid, Random* random) const;
  /// Learns from a scored round: for each routine in turn (fitness on the criteria's scale,
  /// from `low` to `high`), one Sarsa update per step with reward the move's own plus the
  /// routine's score scaled to [0, 1].
  void Learn(const std::vector<Scored>& round, double low, double high);
  /// Learns from a routine that fell `at` seconds into its dance (postures `step` seconds
  /// apart, the first reached at `step`; on music, on its beats): the move under way then ends
  /// the episode with reward -fall_penalty.
  void LearnFall(const Genome& routine, double at);

  [[nodiscard]] const learn::SarsaTable& table() const { return table_; }
  [[nodiscard]] const std::vector<learn::PostureKey>& postures() const { return postures_; }

 private:
  RoutineRounds(space::PostureId base, RoutineRoundsConfig config,
                std::vector<learn::PostureKey> postures, PostureMoves moves);

  space::PostureId base_;
  RoutineRoundsConfig config_;
  std::vector<learn::PostureKey> postures_;
  PostureMoves moves_;
  learn::SarsaTable table_;
};

}  // namespace odori::session
