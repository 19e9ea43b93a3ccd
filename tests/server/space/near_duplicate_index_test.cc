#include "server/space/near_duplicate_index.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace odori::space {
namespace {

// The k-d forest must answer exactly like the quadratic scan, boundary cases included.
TEST(NearDuplicateIndexTest, ForestAgreesWithNaiveScan) {
  constexpr int kDim = 6;
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<int> lattice(-8, 8);  // values on a grid of step 0.5
  std::vector<double> values;
  KdForestIndex forest(values, kDim, 2.0);
  NaiveDuplicateScan naive(values, kDim, 2.0);
  values.reserve(5000 * kDim);  // the index reads through the vector, so it may also reallocate
  int agreements = 0, hits = 0;
  for (int i = 0; i < 5000; ++i) {
    std::vector<double> p(kDim);
    for (double& x : p) x = lattice(rng) * 0.5;
    const bool f = forest.AnyWithin(p), n = naive.AnyWithin(p);
    ASSERT_EQ(f, n) << "query " << i;
    agreements += 1;
    hits += f ? 1 : 0;
    if (!n) {
      const auto row = static_cast<std::uint32_t>(values.size() / kDim);
      values.insert(values.end(), p.begin(), p.end());
      forest.Add(row);
      naive.Add(row);
    }
  }
  EXPECT_EQ(agreements, 5000);
  EXPECT_GT(hits, 100);  // the case exercised both answers
  EXPECT_EQ(forest.size(), naive.size());
}

TEST(NearDuplicateIndexTest, BoundaryIsExclusive) {
  std::vector<double> values = {0.0, 0.0};
  KdForestIndex forest(values, 2, 2.0);
  forest.Add(0);
  EXPECT_FALSE(forest.AnyWithin(std::vector<double>{2.0, 0.0}));
  EXPECT_FALSE(forest.AnyWithin(std::vector<double>{0.0, -2.0}));
  EXPECT_TRUE(forest.AnyWithin(std::vector<double>{1.999, 0.0}));
}

TEST(NearDuplicateIndexTest, ManyIdenticalCoordinatesStillSplit) {
  // Imagined elements share all but one or two coordinates with their parent.
  constexpr int kDim = 12;
  std::vector<double> values;
  KdForestIndex forest(values, kDim, 2.0);
  for (int i = 0; i < 3000; ++i) {
    std::vector<double> p(kDim, 5.0);
    p[i % kDim] = -100.0 + 2.0 * (i / kDim);
    values.insert(values.end(), p.begin(), p.end());
    forest.Add(static_cast<std::uint32_t>(i));
  }
  std::vector<double> q(kDim, 5.0);
  q[3] = -100.0 + 2.0 * 10 + 1.5;
  EXPECT_TRUE(forest.AnyWithin(q));
  q[3] = 500.0;
  EXPECT_FALSE(forest.AnyWithin(q));
}

TEST(NearDuplicateIndexTest, FocusedBatchesAnswerLikeTheNaiveScan) {
  // Rows and queries shaped like imagination's: a few parents, a couple of joints changed.
  constexpr int kDim = 8;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> anywhere(-30.0, 30.0);
  std::uniform_int_distribution<int> lattice(-15, 15);
  std::vector<double> values;
  values.reserve(200000 * kDim);
  KdForestIndex forest(values, kDim, 2.0);
  NaiveDuplicateScan naive(values, kDim, 2.0);
  std::vector<std::vector<double>> parents(4, std::vector<double>(kDim));
  for (auto& p : parents)
    for (double& x : p) x = anywhere(rng);
  int queries = 0, hits = 0;
  for (int batch = 0; batch < 300; ++batch) {
    const auto& parent = parents[batch % parents.size()];
    std::vector<int> free = {static_cast<int>(rng() % kDim)};
    if (batch % 2) free.push_back((free[0] + 1 + static_cast<int>(rng() % (kDim - 1))) % kDim);
    std::sort(free.begin(), free.end());
    forest.FocusBatch(parent, free);
    std::vector<std::uint32_t> added;
    for (int i = 0; i < 40; ++i) {
      std::vector<double> q = parent;
      for (int d : free) q[d] = lattice(rng) * 2.0 + (batch % 3 == 0 ? 0.5 : 0.0);
      const bool f = forest.AnyWithin(q), n = naive.AnyWithin(q);
      ASSERT_EQ(f, n) << "batch " << batch << " query " << i;
      ++queries;
      hits += n ? 1 : 0;
      if (!n && i % 2 == 0) {
        added.push_back(static_cast<std::uint32_t>(values.size() / kDim));
        values.insert(values.end(), q.begin(), q.end());
      }
    }
    for (std::uint32_t r : added) {
      forest.Add(r);
      naive.Add(r);
    }
  }
  EXPECT_EQ(queries, 300 * 40);
  EXPECT_GT(hits, 500);
}

}  // namespace
}  // namespace odori::space
