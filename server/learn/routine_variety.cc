#include "server/learn/routine_variety.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace odori::learn {

RoutineVariety MeasureVariety(std::span<const PostureKey> routine, const MoveSize& move_size) {
  RoutineVariety v;
  v.postures = static_cast<int>(routine.size());
  std::set<PostureKey> seen;
  for (PostureKey p : routine)
    if (!seen.insert(p).second) ++v.repeats;
  v.distinct = static_cast<int>(seen.size());
  if (!move_size || routine.size() < 2) return v;
  // Mean and spread of the move sizes.
  double sum = 0, sum2 = 0;
  const auto n = static_cast<double>(routine.size() - 1);
  for (std::size_t i = 0; i + 1 < routine.size(); ++i) {
    const double m = move_size(routine[i], routine[i + 1]);
    sum += m;
    sum2 += m * m;
  }
  v.move_mean = sum / n;
  v.move_spread = std::sqrt(std::max(0.0, sum2 / n - v.move_mean * v.move_mean));
  return v;
}

}  // namespace odori::learn
