#include "server/space/imagination.h"

#include <algorithm>
#include <cmath>

#include "common/check.h"

namespace odori::space {
namespace {

// Values a joint takes during imagination: lower, lower + 2d, ... up to upper.
std::vector<double> Lattice(const JointDomain& k, double d) {
  const double step = 2.0 * d;
  const auto n = static_cast<std::int64_t>(std::floor((k.upper - k.lower) / step + 1e-9)) + 1;
  std::vector<double> v(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) v[i] = k.lower + static_cast<double>(i) * step;
  return v;
}

// Advances `combo` (sorted positions < n) to the next k-combination; false after the last.
bool NextCombination(std::vector<int>* combo, int n) {
  const int k = static_cast<int>(combo->size());
  for (int i = k - 1; i >= 0; --i) {
    if ((*combo)[i] < n - k + i) {
      ++(*combo)[i];
      for (int j = i + 1; j < k; ++j) (*combo)[j] = (*combo)[j - 1] + 1;
      return true;
    }
  }
  return false;
}

// A coupling both of whose joints lie in the limb, as positions within the limb.
struct LimbCoupling {
  int driver = -1;
  int driven = -1;
  const robot::CouplingLimit* limit = nullptr;
};

std::vector<LimbCoupling> CouplingsWithin(const DanceSpace& space, const Limb& limb,
                                          const robot::CouplingLimits* couplings) {
  std::vector<LimbCoupling> out;
  if (!couplings) return out;
  auto position = [&](const std::string& name) {
    for (std::size_t j = 0; j < limb.joints.size(); ++j)
      if (space.joints()[limb.joints[j]].name == name) return static_cast<int>(j);
    return -1;
  };
  for (const robot::CouplingLimit& c : couplings->limits()) {
    const int a = position(c.driver), b = position(c.driven);
    if (a >= 0 && b >= 0) out.push_back({a, b, &c});
  }
  return out;
}

bool ViolatesCoupling(const DanceSpace& space, const Limb& limb,
                      const std::vector<LimbCoupling>& couplings, const std::vector<double>& v) {
  for (const LimbCoupling& c : couplings) {
    const JointDomain& kd = space.joints()[limb.joints[c.driver]];
    const JointDomain& kv = space.joints()[limb.joints[c.driven]];
    auto [lo, hi] = c.limit->RangeAt(ToRobot(kd.unit, v[c.driver]));
    const double y = ToRobot(kv.unit, v[c.driven]);
    if (y < lo - 1e-9 || y > hi + 1e-9) return true;
  }
  return false;
}

std::int64_t CombinationProductSum(const std::vector<std::int64_t>& sizes, int k) {
  // Sum over k-combinations of the product of sizes: elementary symmetric polynomial e_k.
  std::vector<double> e(static_cast<std::size_t>(k) + 1, 0.0);
  e[0] = 1.0;
  for (std::int64_t s : sizes)
    for (int j = k; j >= 1; --j) e[j] += e[j - 1] * static_cast<double>(s);
  return static_cast<std::int64_t>(std::llround(e[k]));
}

}  // namespace

std::int64_t ImaginationReport::kept() const {
  std::int64_t n = 0;
  for (const LimbImagination& l : limbs) n += l.kept;
  return n;
}

std::int64_t PlannedCandidates(const DanceSpace& space, int limb_index, int k) {
  const Limb& limb = space.limbs()[limb_index];
  if (limb.constraint == Constraint::kConstrained) return 0;
  if (k < 1 || k > static_cast<int>(limb.joints.size())) return 0;
  std::vector<std::int64_t> sizes;
  for (int j : limb.joints)
    sizes.push_back(
        static_cast<std::int64_t>(Lattice(space.joints()[j], limb.neighborhood).size()));
  return space.CountOrigin(limb_index, Origin::kLearned) * CombinationProductSum(sizes, k);
}

ImaginationReport Imagine(DanceSpace* space, const robot::CouplingLimits* couplings,
                          const ImagineOptions& options) {
  ODORI_CHECK(options.joints_per_change >= 1);
  std::vector<int> limbs = options.limbs;
  if (limbs.empty())
    for (std::size_t l = 0; l < space->limbs().size(); ++l) limbs.push_back(static_cast<int>(l));

  // Plan the work so progress can be reported against a total.
  std::int64_t planned = 0;
  for (int l : limbs) {
    std::int64_t n = PlannedCandidates(*space, l, options.joints_per_change);
    if (options.max_candidates > 0) n = std::min(n, options.max_candidates);
    planned += n;
  }
  std::int64_t examined = 0;
  auto report_progress = [&] {
    if (options.progress) options.progress(examined, planned);
  };

  ImaginationReport report;
  for (int l : limbs) {
    const Limb& limb = space->limbs()[l];
    LimbImagination out;
    out.limb = l;
    if (limb.constraint == Constraint::kConstrained) {
      out.constrained = true;
      report.limbs.push_back(out);
      continue;
    }
    const int dim = static_cast<int>(limb.joints.size());
    const int k = std::min(options.joints_per_change, dim);
    ElementTable& table = space->mutable_elements(l);
    const auto capacity = static_cast<std::size_t>(limb.capacity);

    // W: every element the limb already holds, learned or imagined earlier.
    auto finder = MakeFinder(options.index, table.all_values(), dim, 2.0 * limb.neighborhood);
    for (std::size_t r = 0; r < table.size(); ++r) finder->Add(static_cast<std::uint32_t>(r));

    std::vector<std::vector<double>> lattices;
    for (int j : limb.joints) lattices.push_back(Lattice(space->joints()[j], limb.neighborhood));
    const std::vector<LimbCoupling> limb_couplings = options.check_coupling_limits
                                                         ? CouplingsWithin(*space, limb, couplings)
                                                         : std::vector<LimbCoupling>{};

    std::vector<std::size_t> parents;
    for (std::size_t r = 0; r < table.size(); ++r)
      if (table.origin(r) == Origin::kLearned) parents.push_back(r);
    out.parents = static_cast<std::int64_t>(parents.size());

    std::vector<double> parent(dim), candidate(dim);
    std::vector<JointChange> changes;
    std::vector<std::uint32_t> batch;
    bool stop = table.size() >= capacity;
    out.capacity_reached = stop;
    for (std::size_t p = 0; p < parents.size() && !stop; ++p) {
      auto pv = table.values(parents[p]);
      parent.assign(pv.begin(), pv.end());
      const ElementId parent_id = table.id(parents[p]);
      std::vector<int> combo(k);
      for (int i = 0; i < k; ++i) combo[i] = i;
      do {
        // One batch: every value tuple on these joints. Its members differ pairwise by at least
        // 2 d in one of the joints, so none is Same as another and they can join the index
        // together after the batch, exactly as if added one by one.
        std::vector<std::size_t> digit(k, 0);
        candidate = parent;
        for (int i = 0; i < k; ++i) candidate[combo[i]] = lattices[combo[i]][0];
        batch.clear();
        finder->FocusBatch(parent, combo);
        while (true) {
          ++out.candidates;
          ++examined;
          if ((examined & 0xFFFF) == 0) report_progress();
          if (!limb_couplings.empty() &&
              ViolatesCoupling(*space, limb, limb_couplings, candidate)) {
            ++out.coupling_rejected;
          } else if (finder->AnyWithin(candidate)) {
            ++out.same;
          } else {
            changes.clear();
            for (int i = 0; i < k; ++i)
              if (candidate[combo[i]] != parent[combo[i]])
                changes.push_back({combo[i], candidate[combo[i]] - parent[combo[i]]});
            batch.push_back(static_cast<std::uint32_t>(table.size()));
            table.AppendImagined(space->NextId(), candidate, parent_id, changes);
            ++out.kept;
            if (table.size() >= capacity) {
              out.capacity_reached = stop = true;
              break;
            }
          }
          if (options.max_candidates > 0 && out.candidates >= options.max_candidates) {
            out.candidate_cap_reached = stop = true;
            break;
          }
          // Odometer over the value tuple, last joint fastest.
          int i = k - 1;
          for (; i >= 0; --i) {
            const int j = combo[i];
            if (++digit[i] < lattices[j].size()) {
              candidate[j] = lattices[j][digit[i]];
              break;
            }
            digit[i] = 0;
            candidate[j] = lattices[j][0];
          }
          if (i < 0) break;
        }
        for (std::uint32_t r : batch) finder->Add(r);
      } while (!stop && NextCombination(&combo, dim));
    }
    report.limbs.push_back(out);
  }
  examined = planned;
  report_progress();
  return report;
}

}  // namespace odori::space
