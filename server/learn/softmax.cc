#include "server/learn/softmax.h"

#include <algorithm>
#include <cmath>

#include "common/check.h"

namespace odori::learn {

std::vector<double> BoltzmannWeights(std::span<const double> q, double tau) {
  ODORI_CHECK(!q.empty() && tau > 0.0);
  const double top = *std::max_element(q.begin(), q.end());
  std::vector<double> w(q.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) sum += w[i] = std::exp((q[i] - top) / tau);
  for (double& x : w) x /= sum;
  return w;
}

std::size_t SoftmaxChoice(std::span<const double> q, double tau, session::Random* random) {
  const std::vector<double> w = BoltzmannWeights(q, tau);
  const double u = random->Unit();
  double acc = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    acc += w[i];
    if (u < acc) return i;
  }
  return w.size() - 1;  // u within rounding of 1
}

std::vector<PostureKey> ComposeRoutine(const SarsaTable& table, PostureKey start,
                                       std::span<const PostureKey> postures,
                                       const RoutineSettings& settings, session::Random* random) {
  ODORI_CHECK(!postures.empty() && settings.length >= 1);
  std::vector<PostureKey> routine{start};
  std::vector<PostureKey> choices;
  std::vector<double> q;
  while (static_cast<int>(routine.size()) < settings.length) {
    const PostureKey current = routine.back();
    choices.clear();
    q.clear();
    // The routine's last postures, which a candidate pays the repeat cost for returning to.
    const std::size_t window = static_cast<std::size_t>(std::max(0, settings.repeat_window));
    const auto recent =
        routine.end() - static_cast<std::ptrdiff_t>(std::min(window, routine.size()));
    for (PostureKey p : postures) {
      if (!settings.repeat && p == current) continue;
      choices.push_back(p);
      const bool again =
          settings.repeat_cost != 0.0 && std::find(recent, routine.end(), p) != routine.end();
      q.push_back(table.Q(current, p) - (again ? settings.repeat_cost : 0.0));
    }
    ODORI_CHECK(!choices.empty());
    routine.push_back(choices[SoftmaxChoice(q, settings.tau, random)]);
  }
  return routine;
}

void LearnRoutine(SarsaTable* table, std::span<const PostureKey> routine,
                  std::span<const double> rewards) {
  ODORI_CHECK(routine.size() >= 1 && rewards.size() + 1 == routine.size());
  for (std::size_t i = 0; i + 1 < routine.size(); ++i) {
    std::optional<PostureKey> next;
    if (i + 2 < routine.size()) next = routine[i + 2];
    table->Update(routine[i], routine[i + 1], rewards[i], next);
  }
}

}  // namespace odori::learn
