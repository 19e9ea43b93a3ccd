#include "server/session/machine_routing.h"

#include <algorithm>
#include <cmath>

#include "server/session/panel_agreement.h"
#include "server/session/random.h"

namespace odori::session {

MachineRouting::MachineRouting(std::shared_ptr<MachineScorer> scorer, const MachineConfig& config)
    : scorer_(std::move(scorer)), config_(config) {}

void MachineRouting::Route(int generation,
                           const std::vector<std::pair<std::string, Genome>>& candidates) {
  estimates_.clear();
  alone_.clear();
  MachineGeneration m;
  m.generation = generation;
  m.varied = varying_;
  for (const auto& [cid, genome] : candidates)
    if (auto e = scorer_->Estimate(genome)) estimates_[cid] = std::move(*e);
  const std::size_t n = candidates.size();
  const bool earned =
      config_.trust_like_a_rater ? trusted_ : agreement_ && *agreement_ >= config_.threshold;
  m.trusted = earned && estimates_.size() == n;
  if (m.trusted && config_.trust_like_a_rater) {
    // People audit a fixed share: half the machine's least certain (where it learns most),
    // half drawn at random (so that its agreement keeps being measured on candidates it did
    // not choose to show).
    m.share = config_.min_share;
    const std::size_t human = std::clamp<std::size_t>(
        static_cast<std::size_t>(std::ceil(m.share * static_cast<double>(n) - 1e-9)), 2, n);
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    auto uncertainty = [&](std::size_t i) {
      double sum = 0.0;
      for (double x : estimates_.at(candidates[i].first).spread) sum += x;
      return sum;
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return uncertainty(a) > uncertainty(b); });
    const std::size_t least_certain = (human + 1) / 2;
    Random random(0x617564697400ull + static_cast<std::uint64_t>(generation));  // "audit"
    for (std::size_t k = least_certain; k < human; ++k)
      std::swap(order[k], order[k + random.Below(n - k)]);
    for (std::size_t k = human; k < n; ++k) alone_.insert(candidates[order[k]].first);
  } else if (m.trusted) {
    // The better the machine agrees, the fewer candidates humans need to see: half of them the
    // machine's best, half those it is least sure of, so that its errors are where they
    // matter and where it can learn most.
    m.share = std::max(config_.min_share, 1.0 - *agreement_);
    const std::size_t human = std::clamp<std::size_t>(
        static_cast<std::size_t>(std::ceil(m.share * static_cast<double>(n) - 1e-9)), 2, n);
    auto average = [](const std::vector<double>& v) {
      double sum = 0.0;
      for (double x : v) sum += x;
      return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
    };
    std::vector<std::size_t> rest(n);
    for (std::size_t i = 0; i < n; ++i) rest[i] = i;
    auto take_best = [&](std::size_t count, auto key) {
      std::stable_sort(rest.begin(), rest.end(),
                       [&](std::size_t a, std::size_t b) { return key(a) > key(b); });
      rest.erase(rest.begin(), rest.begin() + static_cast<std::ptrdiff_t>(count));
    };
    auto estimate = [&](std::size_t i) -> const MachineEstimate& {
      return estimates_.at(candidates[i].first);
    };
    take_best((human + 1) / 2, [&](std::size_t i) { return average(estimate(i).mean); });
    take_best(human / 2, [&](std::size_t i) { return average(estimate(i).spread); });
    for (std::size_t i : rest) alone_.insert(candidates[i].first);
  }
  m.machine = static_cast<int>(alone_.size());
  m.human = static_cast<int>(n) - m.machine;
  log_.push_back(m);
}

const MachineEstimate* MachineRouting::EstimateOf(const std::string& candidate) const {
  auto it = estimates_.find(candidate);
  return it == estimates_.end() ? nullptr : &it->second;
}

std::vector<PanelScore> MachineRouting::ScoresOf(
    const std::string& candidate, const std::vector<protocol::Criterion>& criteria) const {
  const MachineEstimate& e = estimates_.at(candidate);
  std::vector<PanelScore> scores;
  for (std::size_t c = 0; c < criteria.size(); ++c) {
    PanelScore p;
    p.final = std::clamp(e.mean[c], static_cast<double>(criteria[c].min),
                         static_cast<double>(criteria[c].max));
    p.mean = p.final;
    p.spread = e.spread[c];
    scores.push_back(p);
  }
  return scores;
}

void MachineRouting::MeasureAndKeepSamples(const std::vector<CandidateResult>& results,
                                           std::size_t criteria, const MembersRatings& members) {
  MachineGeneration& m = log_.back();
  // Held out: human-scored candidates the machine predicted before seeing their scores, and
  // whose genome it had not learned from in an earlier generation.
  std::vector<std::vector<std::pair<double, double>>> pairs;  // per candidate: (panel, machine)
  std::vector<std::vector<HeldOutItem>> items(criteria);      // per criterion
  double squared = 0.0;
  for (const CandidateResult& r : results) {
    if (r.machine || learned_.count(r.genome)) continue;
    auto e = estimates_.find(r.candidate);
    if (e == estimates_.end()) continue;
    ++m.held_out;
    pairs.emplace_back();
    const auto rated = members.find(r.candidate);
    for (std::size_t c = 0; c < criteria; ++c) {
      pairs.back().emplace_back(r.criteria[c].final, e->second.mean[c]);
      squared += std::pow(r.criteria[c].final - e->second.mean[c], 2);
      HeldOutItem item{r.criteria[c].final, e->second.mean[c], {}};
      if (rated != members.end() && c < rated->second.size()) item.raters = rated->second[c];
      items[c].push_back(std::move(item));
    }
  }
  if (m.held_out > 0) m.rmse = std::sqrt(squared / static_cast<double>(m.held_out * criteria));
  if (config_.trust_like_a_rater) {
    // Trust is judged on the items of the last few generations pooled: one generation's are
    // too few, and once the machine is trusted, people see only a share of each.
    trust_items_.push_back(std::move(items));
    if (config_.trust_items > 0) {
      // The newest generations that hold `trust_items` together: a trusted machine leaves
      // people only a few candidates a generation, and six generations of those would be too
      // few to judge it by, so that it could never lose its trust.
      auto size = [](const std::vector<std::vector<HeldOutItem>>& g) {
        return g.empty() ? std::size_t{0} : g.front().size();
      };
      std::size_t total = 0;
      for (const auto& generation : trust_items_) total += size(generation);
      while (trust_items_.size() > 1 &&
             total - size(trust_items_.front()) >= static_cast<std::size_t>(config_.trust_items)) {
        total -= size(trust_items_.front());
        trust_items_.pop_front();
      }
    } else {
      while (trust_items_.size() > kTrustGenerations) trust_items_.pop_front();
    }
    std::vector<std::vector<HeldOutItem>> pooled(criteria);
    for (const auto& generation : trust_items_)
      for (std::size_t c = 0; c < criteria && c < generation.size(); ++c)
        pooled[c].insert(pooled[c].end(), generation[c].begin(), generation[c].end());
    TrustRule rule;
    rule.distinct_floor = config_.distinct_floor;
    rule.on_fitness = config_.trust_on_fitness;
    const TrustVerdict verdict = JudgeTrust(
        pooled, trusted_, rule, 0x7472757374ull + static_cast<std::uint64_t>(m.generation));
    trusted_ = verdict.trusted;
    // The first generation people score is drawn at random: that the panel told those apart
    // says nothing of bred ones, so with `vary_first` generations are varied until the panel
    // has been measured on bred candidates (a typical member's agreement on them is defined).
    varying_ = config_.vary_when_indistinct &&
               (verdict.panel_indistinct || (config_.vary_first && !verdict.typical_rater));
    m.agreement = verdict.machine;
    m.typical_rater = verdict.typical_rater;
    m.confidence = verdict.confidence;
    m.pooled = static_cast<int>(verdict.items);
    m.panel_indistinct = verdict.panel_indistinct;
    m.fitness_agreement = verdict.fitness_machine;
    m.fitness_typical_rater = verdict.fitness_typical_rater;
    if (verdict.machine) agreement_ = verdict.machine;
    KeepSamples(results);
    return;
  }
  // Agreement pools the held-out candidates of the last few generations: once the machine
  // scores most of a generation, humans see only its best and its least sure, too few and too
  // alike to judge it by alone.
  held_out_.push_back(std::move(pairs));
  while (held_out_.size() > kAgreementGenerations) held_out_.pop_front();
  std::vector<RatingTable> tables(criteria);
  for (const auto& generation : held_out_)
    for (const auto& candidate : generation)
      for (std::size_t c = 0; c < criteria; ++c)
        tables[c].push_back({candidate[c].first, candidate[c].second});
  if (tables.front().size() >= 3) {
    std::optional<double> lowest;
    for (const RatingTable& t : tables) {
      const auto alpha = KrippendorffAlpha(t, AlphaMetric::kInterval);
      if (!alpha) {
        lowest.reset();
        break;
      }
      lowest = lowest ? std::min(*lowest, *alpha) : *alpha;
    }
    m.agreement = lowest;
    if (lowest) agreement_ = lowest;
  }
  KeepSamples(results);
}

void MachineRouting::KeepSamples(const std::vector<CandidateResult>& results) {
  // Every human score so far: a genome scored again keeps its latest panel score.
  for (const CandidateResult& r : results) {
    if (r.machine) continue;
    std::vector<double> target;
    for (const PanelScore& p : r.criteria) target.push_back(p.final);
    auto [it, added] = learned_.emplace(r.genome, sample_genomes_.size());
    if (added) {
      sample_genomes_.push_back(r.genome);
      sample_targets_.push_back(std::move(target));
    } else {
      sample_targets_[it->second] = std::move(target);
    }
  }
}

std::vector<Genome> MachineRouting::BestScoredByPeople(std::size_t count) const {
  std::vector<std::pair<double, std::size_t>> ranked;
  for (std::size_t i = 0; i < sample_targets_.size(); ++i) {
    double sum = 0.0;
    for (double t : sample_targets_[i]) sum += t;
    ranked.emplace_back(
        sample_targets_[i].empty() ? 0.0 : sum / static_cast<double>(sample_targets_[i].size()), i);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<Genome> best;
  for (std::size_t k = 0; k < ranked.size() && k < count; ++k)
    best.push_back(sample_genomes_[ranked[k].second]);
  return best;
}

std::unique_ptr<MachineScorer::Lesson> MachineRouting::LessonToLearn() {
  return scorer_->Prepare(sample_genomes_, sample_targets_);
}

}  // namespace odori::session
