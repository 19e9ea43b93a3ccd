#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "server/learn/sarsa.h"
#include "server/learn/softmax.h"

namespace odori::learn {

/// How a routine is learned: Sarsa over episodes whose routines Softmax composes from the
/// values learned so far, then one last routine composed the same way.
struct RoutineLearning {
  SarsaSettings sarsa;
  RoutineSettings routine;
  int episodes = 300;
  std::uint64_t seed = 1;
};

/// The reward for moving from posture `from` to posture `to` within a routine.
using StepReward = std::function<double(PostureKey from, PostureKey to)>;

struct LearnedRoutine {
  std::vector<PostureKey> postures;  ///< the composed routine, `start` first
  std::vector<double> rewards;       ///< each of its steps' reward
  SarsaTable table;                  ///< the values it was composed from
  double first_return = 0.0;  ///< mean reward per step over the first tenth of the episodes ...
  double last_return = 0.0;   ///< ... and over the last tenth: how far learning got
};

/// Learns Q over `postures` from `reward` and composes a routine from `start`. Deterministic by
/// `settings.seed`. Precondition: postures has at least two entries and settings are valid.
LearnedRoutine LearnAndCompose(PostureKey start, std::span<const PostureKey> postures,
                               const StepReward& reward, const RoutineLearning& settings);

}  // namespace odori::learn
