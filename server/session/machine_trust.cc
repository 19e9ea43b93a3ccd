#include "server/session/machine_trust.h"

#include <algorithm>

#include "server/session/random.h"

namespace odori::session {
namespace {

// Krippendorff's alpha (interval) of complete pairs, in closed form: with N = 2n values,
// alpha = 1 - (N - 1) sum_u (a_u - b_u)^2 / (N sum_i (v_i - mean)^2), the coincidence-matrix
// definition worked out for two values per unit (KrippendorffAlpha gives the same; the tests
// hold them to it). Linear in the items, so that resampling stays cheap.
std::optional<double> PairAlpha(const std::vector<std::pair<double, double>>& pairs) {
  if (pairs.empty()) return std::nullopt;
  const double n_values = 2.0 * static_cast<double>(pairs.size());
  double sum = 0.0;
  for (const auto& [a, b] : pairs) sum += a + b;
  const double mean = sum / n_values;
  double observed = 0.0, spread = 0.0;
  for (const auto& [a, b] : pairs) {
    observed += (a - b) * (a - b);
    spread += (a - mean) * (a - mean) + (b - mean) * (b - mean);
  }
  if (spread <= 0.0) return std::nullopt;  // every value the same: undefined, not perfect
  return 1.0 - (n_values - 1.0) * observed / (n_values * spread);
}

std::optional<double> Median(std::vector<double> v) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

}  // namespace

CriterionAgreement AgreementOn(const std::vector<HeldOutItem>& items, std::size_t min_rater_items) {
  CriterionAgreement out;
  std::vector<std::pair<double, double>> pairs;
  std::size_t raters = 0;
  for (const HeldOutItem& i : items) {
    pairs.emplace_back(i.panel, i.machine);
    raters = std::max(raters, i.raters.size());
  }
  out.machine = PairAlpha(pairs);
  std::vector<double> members;
  for (std::size_t r = 0; r < raters; ++r) {
    pairs.clear();
    for (const HeldOutItem& i : items) {
      if (r >= i.raters.size() || !i.raters[r]) continue;
      double others = 0.0;
      int count = 0;
      for (std::size_t o = 0; o < i.raters.size(); ++o)
        if (o != r && i.raters[o]) {
          others += *i.raters[o];
          ++count;
        }
      if (count > 0) pairs.emplace_back(*i.raters[r], others / count);
    }
    if (pairs.size() < min_rater_items) continue;
    if (auto alpha = PairAlpha(pairs)) members.push_back(*alpha);
  }
  out.typical_rater = Median(std::move(members));
  return out;
}

std::vector<HeldOutItem> FitnessItems(const std::vector<std::vector<HeldOutItem>>& by_criterion) {
  std::vector<HeldOutItem> out;
  if (by_criterion.empty()) return out;
  const auto criteria = static_cast<double>(by_criterion.size());
  for (std::size_t i = 0; i < by_criterion.front().size(); ++i) {
    HeldOutItem f;
    std::size_t raters = 0;
    for (const auto& items : by_criterion) raters = std::max(raters, items[i].raters.size());
    std::vector<double> sums(raters, 0.0);
    std::vector<bool> complete(raters, true);
    for (const auto& items : by_criterion) {
      const HeldOutItem& item = items[i];
      f.panel += item.panel / criteria;
      f.machine += item.machine / criteria;
      for (std::size_t r = 0; r < raters; ++r) {
        const bool rated = r < item.raters.size() && item.raters[r];
        complete[r] = complete[r] && rated;
        if (rated) sums[r] += *item.raters[r];
      }
    }
    f.raters.resize(raters);
    for (std::size_t r = 0; r < raters; ++r)
      if (complete[r]) f.raters[r] = sums[r] / criteria;
    out.push_back(std::move(f));
  }
  return out;
}

TrustVerdict JudgeTrust(const std::vector<std::vector<HeldOutItem>>& by_criterion, bool trusted_now,
                        const TrustRule& rule, std::uint64_t seed) {
  TrustVerdict v;
  v.trusted = trusted_now;
  if (by_criterion.empty()) return v;
  v.items = by_criterion.front().size();
  // The lowest over criteria of each (nullopt when any criterion leaves it undefined), and
  // whether the machine is at least typical on every criterion (not merely on the lowest).
  auto judge = [&](const std::vector<std::vector<HeldOutItem>>& criteria, TrustVerdict* out) {
    bool machine_defined = true, typical_defined = true, at_least = true;
    for (const std::vector<HeldOutItem>& items : criteria) {
      const CriterionAgreement a = AgreementOn(items, rule.min_rater_items);
      machine_defined = machine_defined && a.machine.has_value();
      typical_defined = typical_defined && a.typical_rater.has_value();
      // With the floor, the machine must match the better of a typical member and the level
      // at which a panel can tell candidates apart at all.
      const double bar = a.typical_rater && rule.distinct_floor
                             ? std::max(*a.typical_rater, rule.indistinct_below)
                             : a.typical_rater.value_or(0.0);
      at_least = at_least && a.machine && a.typical_rater && *a.machine >= bar;
      if (a.machine) out->machine = out->machine ? std::min(*out->machine, *a.machine) : *a.machine;
      if (a.typical_rater)
        out->typical_rater =
            out->typical_rater ? std::min(*out->typical_rater, *a.typical_rater) : *a.typical_rater;
    }
    if (!machine_defined) out->machine.reset();
    if (!typical_defined) out->typical_rater.reset();
    return at_least;
  };
  judge(by_criterion, &v);
  // Whether people can tell the candidates apart is a matter of each criterion they rate.
  v.panel_indistinct = v.typical_rater && *v.typical_rater < rule.indistinct_below;
  std::vector<std::vector<HeldOutItem>> fitness;
  if (rule.on_fitness) {
    fitness.push_back(FitnessItems(by_criterion));
    TrustVerdict on_fitness;
    judge(fitness, &on_fitness);
    v.fitness_machine = on_fitness.machine;
    v.fitness_typical_rater = on_fitness.typical_rater;
  }
  if (v.items < rule.min_items) return v;  // too few to decide: the machine stays as it is
  const std::vector<std::vector<HeldOutItem>>& judged = rule.on_fitness ? fitness : by_criterion;
  Random random(seed);
  int wins = 0;
  std::vector<std::vector<HeldOutItem>> resampled(judged.size());
  std::vector<std::size_t> picks(v.items);
  for (int b = 0; b < rule.resamples; ++b) {
    for (std::size_t& p : picks) p = random.Below(v.items);
    for (std::size_t c = 0; c < judged.size(); ++c) {
      resampled[c].clear();
      for (std::size_t p : picks) resampled[c].push_back(judged[c][p]);
    }
    TrustVerdict ignored;
    if (judge(resampled, &ignored)) ++wins;
  }
  v.confidence = rule.resamples > 0 ? static_cast<double>(wins) / rule.resamples : 0.0;
  v.trusted = v.confidence >= (trusted_now ? rule.keep_confidence : rule.gain_confidence);
  return v;
}

}  // namespace odori::session
