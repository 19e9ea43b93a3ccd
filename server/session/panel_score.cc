#include "server/session/panel_score.h"

#include <algorithm>
#include <cmath>

#include "common/check.h"

namespace odori::session {

PanelScore Aggregate(std::span<const int> scores) {
  ODORI_CHECK(!scores.empty());
  PanelScore out;
  out.count = static_cast<int>(scores.size());
  const auto [lo, hi] = std::minmax_element(scores.begin(), scores.end());
  out.min = *lo;
  out.max = *hi;
  double sum = 0.0;
  for (int s : scores) sum += s;
  out.mean = sum / out.count;
  double squares = 0.0;
  for (int s : scores) squares += (s - out.mean) * (s - out.mean);
  out.spread = out.count > 1 ? std::sqrt(squares / (out.count - 1)) : 0.0;
  out.final = out.count >= 3 ? (sum - out.min - out.max) / (out.count - 2) : out.mean;
  return out;
}

}  // namespace odori::session
