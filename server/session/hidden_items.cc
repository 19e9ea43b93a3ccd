#include "server/session/hidden_items.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <utility>

#include "common/check.h"

namespace odori::session {

void HiddenItems::HideIn(std::vector<std::string>* order, const std::string& evaluator,
                         int generation, std::size_t candidates, const Genome* reference,
                         int repeats, const ScoreSheet& scores, const GenerationHistory& history,
                         Random* random) {
  auto hide = [&](Genome genome, std::string original) {
    const std::string id = CandidateId(generation, candidates + static_cast<std::size_t>(made_++));
    items_[id] = HiddenItem{evaluator, std::move(genome), generation, std::move(original)};
    order->insert(order->begin() + static_cast<std::ptrdiff_t>(random->Below(order->size() + 1)),
                  id);
  };
  if (reference) hide(*reference, "");
  if (repeats <= 0) return;
  // What this evaluator scored in earlier generations, in an order that does not depend on
  // how the scores are stored.
  std::vector<std::pair<int, std::string>> earlier;
  for (const auto& [score_id, s] : scores.all())
    if (s.evaluator == evaluator && s.generation < generation && !items_.count(s.candidate))
      earlier.emplace_back(s.generation, s.candidate);
  std::sort(earlier.begin(), earlier.end());
  auto genome_of = [&](const std::string& candidate) -> const Genome& {
    for (const auto& results : history)
      for (const CandidateResult& r : results)
        if (r.candidate == candidate) return r.genome;
    ODORI_CHECK_MSG(false, "a scored candidate of an earlier generation is in its results");
    return history.front().front().genome;
  };
  for (int k = 0; k < repeats && !earlier.empty(); ++k) {
    const std::size_t pick = random->Below(earlier.size());
    const std::string original = earlier[pick].second;
    earlier.erase(earlier.begin() + static_cast<std::ptrdiff_t>(pick));
    hide(genome_of(original), original);
  }
}

EvaluatorChecks HiddenItems::ChecksOf(const std::string& evaluator, const ScoreSheet& scores,
                                      const std::vector<protocol::Criterion>& criteria) const {
  EvaluatorChecks checks;
  std::size_t retention = 0;  // the paper's retention criterion, else the first
  for (std::size_t c = 0; c < criteria.size(); ++c)
    if (criteria[c].name == "basic feature retention") retention = c;
  const protocol::Criterion& r = criteria[retention];
  std::unordered_map<std::string, const StoredScore*> mine;
  for (const auto& [score_id, s] : scores.all())
    if (s.evaluator == evaluator) mine[s.candidate] = &s;
  auto value = [](const StoredScore& s, const std::string& name) {
    for (const auto& [n, v] : s.scores)
      if (n == name) return v;
    return 0;
  };
  double difference = 0.0;
  for (const auto& [candidate, s] : mine) {
    const auto hidden = items_.find(candidate);
    if (hidden == items_.end()) continue;
    if (hidden->second.original.empty()) {
      ++checks.reference_shown;
      if (2 * value(*s, r.name) < r.min + r.max) ++checks.reference_low;
      continue;
    }
    const auto first = mine.find(hidden->second.original);
    if (first == mine.end()) continue;
    ++checks.repeats;
    for (const protocol::Criterion& c : criteria)
      difference += std::abs(value(*s, c.name) - value(*first->second, c.name)) /
                    static_cast<double>(criteria.size());
  }
  if (checks.repeats > 0) checks.repeat_difference = difference / checks.repeats;
  if (checks.reference_shown > 0 && checks.reference_low * 100 > 15 * checks.reference_shown)
    checks.flags.push_back("scored the hidden reference low on retention in " +
                           std::to_string(checks.reference_low) + " of " +
                           std::to_string(checks.reference_shown) + " showings (over 15%)");
  if (checks.repeats >= 2 && checks.repeat_difference > 2.0)
    checks.flags.push_back("scores a repeated candidate " +
                           std::to_string(checks.repeat_difference).substr(0, 4) +
                           " points apart on average (over 2)");
  return checks;
}

}  // namespace odori::session
