#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "server/space/dance_space.h"
#include "server/space/near_duplicate_index.h"
#include "sim/robot/coupling_limits.h"

namespace odori::space {

/// How to imagine.
struct ImagineOptions {
  /// Joints changed together: 1 is Algorithm 1 of the paper, 2 its two-joint variant, k > 2 the
  /// general variant (every k-combination of the limb's joints over their full lattices).
  int joints_per_change = 1;
  /// Stop a limb after this many candidates (0: no cap). Needed in practice for k > 2.
  std::int64_t max_candidates = 0;
  /// Limbs to imagine on (indices); empty means every free limb. Constrained limbs never imagine.
  std::vector<int> limbs;
  /// Drop candidates that break a joint-dependent (anti-collision) limit within the limb.
  bool check_coupling_limits = true;
  IndexKind index = IndexKind::kKdForest;
  /// Called now and then with (candidates examined, candidates planned) over all limbs.
  std::function<void(std::int64_t, std::int64_t)> progress;
};

/// What imagination did on one limb.
struct LimbImagination {
  int limb = -1;
  bool constrained = false;            ///< D_i = 1: skipped
  std::int64_t parents = 0;            ///< learned elements used as parents
  std::int64_t candidates = 0;         ///< new elements formed
  std::int64_t kept = 0;               ///< added to the space
  std::int64_t same = 0;               ///< dropped: Same as a stored element (Eq. 3)
  std::int64_t coupling_rejected = 0;  ///< dropped: outside a joint-dependent limit
  bool capacity_reached = false;
  bool candidate_cap_reached = false;
};

struct ImaginationReport {
  std::vector<LimbImagination> limbs;
  [[nodiscard]] std::int64_t kept() const;
};

/// Candidates imagination would form on a limb: parents x sum over k-combinations of the
/// product of lattice sizes (floor((upper - lower) / 2d) + 1 values per joint).
std::int64_t PlannedCandidates(const DanceSpace& space, int limb, int joints_per_change);

/// Algorithm 1 and its k-joint generalisation. For each free limb, each learned element (in
/// order), each k-combination of the limb's joints (in order) and each value tuple on the joints'
/// domains with step 2 d_i: a new element equal to its parent except in those joints, kept if
/// no stored element of the limb is Same (Eq. 3). A limb stops when it holds `capacity` elements.
/// Deterministic: the same space and options give the same elements in the same order.
/// `couplings` may be null (no coupling check).
ImaginationReport Imagine(DanceSpace* space, const robot::CouplingLimits* couplings,
                          const ImagineOptions& options);

}  // namespace odori::space
