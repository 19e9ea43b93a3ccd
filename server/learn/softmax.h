#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "server/learn/sarsa.h"
#include "server/session/random.h"

namespace odori::learn {

/// Boltzmann probabilities exp(q_i / tau) / sum_j exp(q_j / tau), computed without overflow.
/// Precondition: q is not empty and tau > 0.
std::vector<double> BoltzmannWeights(std::span<const double> q, double tau);

/// Softmax selection: an index drawn with the Boltzmann probabilities of q at temperature tau.
std::size_t SoftmaxChoice(std::span<const double> q, double tau, session::Random* random);

/// The repeat cost `odori compose` uses unless told otherwise (in Q's units: a step's reward is
/// at most about 1, so this outweighs most of what one move can earn).
inline constexpr double kDefaultRepeatCost = 1.0;
/// How far back a posture counts as recent: the last 4 postures of the routine.
inline constexpr int kDefaultRepeatWindow = 4;

struct RoutineSettings {
  int length = 8;       ///< Y: postures in the routine, the start included
  double tau = 0.5;     ///< temperature: low follows Q greedily, high explores
  bool repeat = false;  ///< whether a posture may directly follow itself
  /// Subtracted from Q(current, candidate) when the candidate is among the routine's last
  /// `repeat_window` postures, so that a routine does not return to what it just danced; 0
  /// leaves the choice to Q alone (and the draws exactly as without it).
  double repeat_cost = 0.0;
  int repeat_window = kDefaultRepeatWindow;
};

/// Composes a routine of `settings.length` postures from `start`, each next one chosen among
/// `postures` by Softmax over Q(current, candidate), less the repeat cost for a candidate
/// danced within the last `repeat_window` postures. Deterministic for a given generator state.
/// Precondition: postures is not empty (and has two entries if repeats are not allowed).
std::vector<PostureKey> ComposeRoutine(const SarsaTable& table, PostureKey start,
                                       std::span<const PostureKey> postures,
                                       const RoutineSettings& settings, session::Random* random);

/// Learns from a danced routine: one Sarsa update per step with that step's reward
/// (rewards[i] is for moving from routine[i] to routine[i + 1]). Precondition: rewards has one
/// entry per step.
void LearnRoutine(SarsaTable* table, std::span<const PostureKey> routine,
                  std::span<const double> rewards);

}  // namespace odori::learn
