#include "server/learn/routine_learning.h"

#include <algorithm>

#include "server/session/random.h"

namespace odori::learn {
namespace {

// The rewards of a routine's steps, and their mean.
double Rewards(std::span<const PostureKey> routine, const StepReward& reward,
               std::vector<double>* out) {
  out->clear();
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < routine.size(); ++i)
    sum += out->emplace_back(reward(routine[i], routine[i + 1]));
  return out->empty() ? 0.0 : sum / static_cast<double>(out->size());
}

}  // namespace

LearnedRoutine LearnAndCompose(PostureKey start, std::span<const PostureKey> postures,
                               const StepReward& reward, const RoutineLearning& settings) {
  LearnedRoutine out{{}, {}, SarsaTable(settings.sarsa), 0.0, 0.0};
  session::Random random(settings.seed);
  std::vector<double> rewards;
  // The first and the last tenth of the episodes, for how far learning got.
  const int tenth = std::max(1, settings.episodes / 10);
  for (int episode = 0; episode < settings.episodes; ++episode) {
    const auto routine = ComposeRoutine(out.table, start, postures, settings.routine, &random);
    const double mean = Rewards(routine, reward, &rewards);
    if (episode < tenth) out.first_return += mean / std::min(tenth, settings.episodes);
    if (episode >= settings.episodes - tenth) out.last_return += mean / std::min(tenth, settings.episodes);
    LearnRoutine(&out.table, routine, rewards);
  }
  out.postures = ComposeRoutine(out.table, start, postures, settings.routine, &random);
  Rewards(out.postures, reward, &out.rewards);
  return out;
}

}  // namespace odori::learn
