#include "server/session/routine_rounds.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "server/learn/routine_learning.h"
#include "server/learn/softmax.h"

namespace odori::session {

PostureMoves::PostureMoves(const space::DanceSpace& space,
                           std::span<const space::PostureId> postures, double smoothness)
    : smoothness_(smoothness) {
  for (space::PostureId id : postures) {
    const space::Posture* p = space.FindPosture(id);
    if (!p) continue;
    std::vector<double>& x = where_[id];
    for (space::ElementId e : p->elements)
      if (const auto ref = space.FindElement(e)) {
        const std::vector<double> v = space.ScaledValues(ref->limb, ref->row);
        x.insert(x.end(), v.begin(), v.end());
      }
    // Scores are 1-10 with the paper's criteria; an unscored posture counts as the middle.
    score_[id] = std::clamp((p->aesthetic.value_or(5.5) - 1.0) / 9.0, 0.0, 1.0);
  }
}

double PostureMoves::MoveSize(space::PostureId from, space::PostureId to) const {
  const auto x = where_.find(from), y = where_.find(to);
  if (x == where_.end() || y == where_.end()) return 0.0;
  const std::size_t n = std::min(x->second.size(), y->second.size());
  double d2 = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    d2 += (x->second[i] - y->second[i]) * (x->second[i] - y->second[i]);
  return n ? std::sqrt(d2 / static_cast<double>(n)) : 0.0;
}

double PostureMoves::Reward(space::PostureId from, space::PostureId to) const {
  const auto x = where_.find(from), y = where_.find(to);
  const auto s = score_.find(to);
  if (x == where_.end() || y == where_.end() || s == score_.end()) return 0.0;
  return s->second - smoothness_ * MoveSize(from, to);
}

space::Routine DancedRoutine(const Genome& postures, double step, std::string name) {
  space::Routine r;
  r.name = std::move(name);
  for (std::size_t i = 0; i < postures.size(); ++i)
    r.steps.push_back({postures[i], step * static_cast<double>(i + 1)});
  return r;
}

double OnStepGrid(double at, const std::vector<double>& beats, std::size_t postures, double step) {
  const std::size_t n = std::min(postures, beats.size());
  if (n < 2) return at;
  const double start = beats[0];
  for (std::size_t i = 1; i < n; ++i)
    if (at <= beats[i] - start) {
      const double from = beats[i - 1] - start, to = beats[i] - start;
      const double fraction = to > from ? (at - from) / (to - from) : 1.0;
      return step * (static_cast<double>(i - 1) + std::max(0.0, fraction));
    }
  return step * static_cast<double>(n - 1) + (at - (beats[n - 1] - start));
}

RoutineRounds::RoutineRounds(space::PostureId base, RoutineRoundsConfig config,
                             std::vector<learn::PostureKey> postures, PostureMoves moves)
    : base_(base),
      config_(config),
      postures_(std::move(postures)),
      moves_(std::move(moves)),
      table_(learn::SarsaSettings{config.alpha, config.gamma}) {}

Result<RoutineRounds> RoutineRounds::Create(const space::DanceSpace& space,
                                            const space::Posture& base,
                                            const RoutineRoundsConfig& config,
                                            std::int64_t below_id, std::uint64_t seed) {
  if (config.length < 2 || config.length > 50)
    return Error{"routines.length", "must be from 2 to 50"};
  if (!(config.tau >= 1e-3 && config.tau <= 100.0))
    return Error{"routines.tau", "must be from 0.001 to 100"};
  if (!(config.alpha > 0.0 && config.alpha <= 1.0))
    return Error{"routines.alpha", "must be above 0 and at most 1"};
  if (!(config.gamma >= 0.0 && config.gamma <= 1.0))
    return Error{"routines.gamma", "must be from 0 to 1"};
  if (!(config.step >= 0.2 && config.step <= 10.0))
    return Error{"routines.step", "must be from 0.2 to 10 seconds"};
  if (!(config.smoothness >= 0.0 && config.smoothness <= 10.0))
    return Error{"routines.smoothness", "must be from 0 to 10"};
  if (config.warmup < 0 || config.warmup > 100000)
    return Error{"routines.warmup", "must be from 0 to 100000"};
  if (!(config.fall_penalty >= 0.0 && config.fall_penalty <= 10.0))
    return Error{"routines.fall_penalty", "must be from 0 to 10"};
  if (!(config.repeat_cost >= 0.0 && config.repeat_cost <= 100.0))
    return Error{"routines.repeat_cost", "must be from 0 to 100"};
  if (config.repeat_window < 1 || config.repeat_window > 50)
    return Error{"routines.repeat_window", "must be from 1 to 50"};
  if (!config.music.empty() && config.beats.size() < static_cast<std::size_t>(config.length))
    return Error{"routines.music", config.music + " has " + std::to_string(config.beats.size()) +
                                       " beats tracked in it; routines of " +
                                       std::to_string(config.length) + " postures need " +
                                       std::to_string(config.length)};
  std::vector<learn::PostureKey> postures;
  for (const space::Posture& p : space.postures())
    if (p.aesthetic && p.id != base.id && (!below_id || p.id < below_id)) postures.push_back(p.id);
  if (postures.size() < 2)
    return Error{"routines", "the space has " + std::to_string(postures.size()) +
                                 " scored posture(s) to compose from; a routine needs at least "
                                 "two (every finished posture session leaves its best three)"};
  std::vector<space::PostureId> all = postures;
  all.push_back(base.id);
  RoutineRounds rounds(base.id, config, postures, PostureMoves(space, all, config.smoothness));
  if (config.warmup > 0) {
    learn::RoutineLearning warm;
    warm.sarsa = {config.alpha, config.gamma};
    warm.routine.length = config.length;
    warm.routine.tau = config.tau;
    warm.routine.repeat_cost = config.repeat_cost;
    warm.routine.repeat_window = config.repeat_window;
    warm.episodes = config.warmup;
    warm.seed = seed;
    const PostureMoves& moves = rounds.moves_;
    rounds.table_ =
        learn::LearnAndCompose(
            base.id, rounds.postures_,
            [&moves](learn::PostureKey a, learn::PostureKey b) { return moves.Reward(a, b); }, warm)
            .table;
  }
  return rounds;
}

std::vector<Genome> RoutineRounds::Compose(int count, Random* random) const {
  learn::RoutineSettings settings;
  settings.length = config_.length;
  settings.tau = config_.tau;
  settings.repeat_cost = config_.repeat_cost;
  settings.repeat_window = config_.repeat_window;
  std::vector<Genome> out;
  std::set<Genome> seen;
  // A few draws per routine to keep a round's routines distinct; a small space may not allow it.
  for (int tries = 0; static_cast<int>(out.size()) < count; ++tries) {
    Genome routine = learn::ComposeRoutine(table_, base_, postures_, settings, random);
    if (seen.insert(routine).second || tries >= 8 * count) out.push_back(std::move(routine));
  }
  return out;
}

Genome RoutineRounds::ComposeOne(const std::set<Genome>& avoid, Random* random) const {
  learn::RoutineSettings settings;
  settings.length = config_.length;
  settings.tau = config_.tau;
  settings.repeat_cost = config_.repeat_cost;
  settings.repeat_window = config_.repeat_window;
  Genome routine;
  for (int tries = 0; tries < 8; ++tries) {
    routine = learn::ComposeRoutine(table_, base_, postures_, settings, random);
    if (!avoid.count(routine)) break;
  }
  return routine;
}

void RoutineRounds::LearnFall(const Genome& routine, double at) {
  if (routine.size() < 2) return;
  // On music, posture i is danced at beats[i] - beats[0] into the dance: the same point between
  // the same two postures on the step grid.
  if (!config_.beats.empty()) at = OnStepGrid(at, config_.beats, routine.size(), config_.step);
  // Posture i is reached at step * (i + 1): a fall at `at` happened on the way to posture
  // ceil(at / step) - 1, the move from the one before it (the first move when it fell while
  // reaching the base, the last when it fell holding the end).
  const double reached = std::ceil(at / config_.step) - 1.0;
  const auto to =
      static_cast<std::size_t>(std::clamp(reached, 1.0, static_cast<double>(routine.size() - 1)));
  table_.Update(routine[to - 1], routine[to], -config_.fall_penalty, std::nullopt);
}

void RoutineRounds::Learn(const std::vector<Scored>& round, double low, double high) {
  std::vector<double> rewards;
  for (const Scored& s : round) {
    const double score = high > low ? std::clamp((s.fitness - low) / (high - low), 0.0, 1.0) : 0.5;
    rewards.clear();
    for (std::size_t i = 0; i + 1 < s.genome.size(); ++i)
      rewards.push_back(moves_.Reward(s.genome[i], s.genome[i + 1]) + score);
    learn::LearnRoutine(&table_, s.genome, rewards);
  }
}

}  // namespace odori::session
