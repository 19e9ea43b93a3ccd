#include "server/session/panel_agreement.h"

#include <gtest/gtest.h>

namespace odori::session {
namespace {

constexpr std::nullopt_t _ = std::nullopt;

// Krippendorff's worked example (reliability data "C": 4 observers, 12 units, missing values),
// as in "Computing Krippendorff's Alpha-Reliability" and the irr package's documentation.
RatingTable KrippendorffExample() {
  return {{1, 1, _, 1}, {2, 2, 3, 2}, {3, 3, 3, 3}, {3, 3, 3, 3}, {2, 2, 2, 2}, {1, 2, 3, 4},
          {4, 4, 4, 4}, {1, 1, 2, 1}, {2, 2, 2, 2}, {_, 5, 5, 5}, {_, _, 1, 1}, {_, _, 3, _}};
}

TEST(KrippendorffAlpha, MatchesThePublishedWorkedExample) {
  EXPECT_NEAR(*KrippendorffAlpha(KrippendorffExample(), AlphaMetric::kNominal), 0.743, 5e-4);
  EXPECT_NEAR(*KrippendorffAlpha(KrippendorffExample(), AlphaMetric::kOrdinal), 0.815, 5e-4);
  EXPECT_NEAR(*KrippendorffAlpha(KrippendorffExample(), AlphaMetric::kInterval), 0.849, 5e-4);
}

TEST(KrippendorffAlpha, PerfectAgreementIsOneAndUndefinedCasesAreSaid) {
  EXPECT_DOUBLE_EQ(*KrippendorffAlpha({{1, 1}, {5, 5}, {3, 3, 3}}, AlphaMetric::kInterval), 1.0);
  EXPECT_FALSE(KrippendorffAlpha({{4, 4}, {4, 4}}, AlphaMetric::kInterval));  // no variation
  EXPECT_FALSE(KrippendorffAlpha({{4, _}, {_, 2}}, AlphaMetric::kInterval));  // nothing pairable
  EXPECT_FALSE(KrippendorffAlpha({}, AlphaMetric::kNominal));
  // Systematic disagreement goes below zero.
  EXPECT_LT(*KrippendorffAlpha({{1, 10}, {10, 1}, {1, 10}, {10, 1}}, AlphaMetric::kInterval), 0.0);
}

TEST(IntraclassCorrelation, MatchesShroutAndFleiss) {
  // Shrout & Fleiss (1979), Table 2: six targets rated by four judges; ICC(2,1) = .29 and
  // ICC(2,4) = .62 in their Table 4.
  const std::vector<std::vector<double>> ratings = {{9, 2, 5, 8}, {6, 1, 3, 2},  {8, 4, 6, 8},
                                                    {7, 1, 2, 6}, {10, 5, 6, 9}, {6, 2, 4, 7}};
  auto icc = IntraclassCorrelation(ratings);
  ASSERT_TRUE(icc);
  EXPECT_NEAR(icc->single, 0.29, 0.005);
  EXPECT_NEAR(icc->average, 0.62, 0.005);
  EXPECT_FALSE(IntraclassCorrelation({{1, 2}}));
  EXPECT_FALSE(IntraclassCorrelation({{1, 2}, {3}}));
}

TEST(IntraclassCorrelation, OverTheCompleteRowsOfATableWithGaps) {
  // The Shrout & Fleiss table with a fifth rater who rated nothing and two half-rated extra
  // targets: the same ICCs, from the six complete targets and four judges.
  RatingTable table = {{9, 2, 5, 8, std::nullopt},  {6, 1, 3, 2, std::nullopt},
                       {8, 4, 6, 8, std::nullopt},  {7, 1, 2, 6, std::nullopt},
                       {10, 5, 6, 9, std::nullopt}, {6, 2, 4, 7, std::nullopt},
                       {3, std::nullopt, 4, 5, std::nullopt},
                       {std::nullopt, std::nullopt, std::nullopt, 1, std::nullopt}};
  auto icc = IntraclassCorrelationOfCompleteRows(table);
  ASSERT_TRUE(icc);
  EXPECT_EQ(icc->targets, 6u);
  EXPECT_EQ(icc->judges, 4u);
  EXPECT_NEAR(icc->icc.single, 0.29, 0.005);
  EXPECT_NEAR(icc->icc.average, 0.62, 0.005);
  EXPECT_FALSE(IntraclassCorrelationOfCompleteRows({}));
}

}  // namespace
}  // namespace odori::session
