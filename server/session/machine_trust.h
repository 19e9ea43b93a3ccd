#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace odori::session {

/// One held-out candidate on one criterion: the panel's final score (its trimmed mean), what the
/// machine predicted before it saw any score, and each panel member's own rating (nullopt where
/// they did not rate it; the same panel member in the same place for every item).
struct HeldOutItem {
  double panel = 0.0;
  double machine = 0.0;
  std::vector<std::optional<double>> raters;
};

/// The rule by which the machine may score alone: it must agree with the panel at least as well
/// as a typical member of the panel agrees with the rest of it. Agreement is Krippendorff's
/// alpha (interval) of a pair of columns: the machine's prediction against the panel's final
/// score; a member's rating against the mean of the others' on the same item (leave one rater
/// out), typical being the median over members with `min_rater_items` such items. On every
/// criterion, over the pooled held-out items. The verdict's confidence is the share of paired
/// bootstrap resamples of the items (the same items for the machine and the members) in which
/// the machine is at least typical on every criterion.
struct TrustRule {
  std::size_t min_items = 20;        ///< fewer pooled items decide nothing
  std::size_t min_rater_items = 10;  ///< a member counts with this many items shared with others
  int resamples = 400;
  double gain_confidence = 0.8;  ///< an untrusted machine becomes trusted at this confidence
  double keep_confidence = 0.5;  ///< a trusted machine stays trusted down to this one
  /// Below this, the typical member's agreement says the panel cannot tell the candidates
  /// apart: asking people to rate them buys little.
  double indistinct_below = 0.2;
  /// Whether the machine must also agree at least `indistinct_below` itself: beating members
  /// who cannot tell the candidates apart is no evidence (false: sessions journaled before).
  bool distinct_floor = false;
  /// Whether the machine is judged on the fitness evolution selects by (each item's mean over
  /// the criteria, for the machine, the panel and each member) rather than on every criterion
  /// alone (false: sessions journaled before). Its scores count only through fitness, and a
  /// member's error on one criterion is partly made good on the other, as the machine's is.
  bool on_fitness = false;
};

/// What the rule found on the pooled items.
struct TrustVerdict {
  std::size_t items = 0;  ///< held-out items pooled (per criterion)
  /// The lowest over criteria of the machine's agreement, and of the typical member's; nullopt
  /// while undefined (too few items, no variance, or no member with enough items).
  std::optional<double> machine;
  std::optional<double> typical_rater;
  /// With TrustRule::on_fitness, the machine's agreement and the typical member's on fitness.
  std::optional<double> fitness_machine;
  std::optional<double> fitness_typical_rater;
  double confidence = 0.0;  ///< as TrustRule says; 0 when nothing could be compared
  bool trusted = false;
  bool panel_indistinct = false;  ///< the typical member agrees below `indistinct_below`
};

/// Each candidate's item on fitness: the mean over criteria of the panel's final scores, of the
/// machine's predictions and of each member's ratings (a member who did not rate it on every
/// criterion has none). `by_criterion` holds each criterion's items in the same candidate order.
std::vector<HeldOutItem> FitnessItems(const std::vector<std::vector<HeldOutItem>>& by_criterion);

/// Judges the machine on `by_criterion` (each criterion's items, in the same candidate order),
/// given whether it is trusted now (hysteresis). Deterministic for a `seed`.
TrustVerdict JudgeTrust(const std::vector<std::vector<HeldOutItem>>& by_criterion, bool trusted_now,
                        const TrustRule& rule, std::uint64_t seed);

/// The machine's agreement and the typical member's on one criterion's items (nullopt as
/// TrustVerdict says).
struct CriterionAgreement {
  std::optional<double> machine;
  std::optional<double> typical_rater;
};
CriterionAgreement AgreementOn(const std::vector<HeldOutItem>& items, std::size_t min_rater_items);

}  // namespace odori::session
