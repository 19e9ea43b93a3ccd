#include "server/session/candidates.h"

namespace odori::session {

std::string CandidateId(int generation, std::size_t n) {
  return "g" + std::to_string(generation) + "c" + std::to_string(n);
}

std::optional<int> GenerationOfCandidate(std::string_view candidate) {
  // "g", digits, "c", digits: the digits between are the generation (at most nine of them,
  // so that it fits an int).
  const std::size_t c = candidate.find('c', 1);
  if (candidate.size() < 4 || candidate[0] != 'g' || c == std::string_view::npos || c == 1 ||
      c + 1 == candidate.size() || c > 10)
    return std::nullopt;
  int generation = 0;
  for (std::size_t i = 1; i < c; ++i) {
    if (candidate[i] < '0' || candidate[i] > '9') return std::nullopt;
    generation = generation * 10 + (candidate[i] - '0');
  }
  for (std::size_t i = c + 1; i < candidate.size(); ++i)
    if (candidate[i] < '0' || candidate[i] > '9') return std::nullopt;
  return generation;
}

}  // namespace odori::session
