#include "server/space/choregraphe_curve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace odori::space::choregraphe {
namespace {

std::vector<CurveKey> Keys(std::vector<std::pair<double, double>> points) {
  std::vector<CurveKey> keys;
  for (const auto& [frame, value] : points) keys.push_back({frame, value});
  ResolveAutoHandles(keys);
  return keys;
}

// A Bezier's value where its abscissa is x, found by brute force over the parameter: the
// reference for segments whose abscissa is not linear in t.
double BruteForce(double x0, double x1, double x2, double x3, double y0, double y1, double y2,
                  double y3, double x) {
  auto b = [](double p0, double p1, double p2, double p3, double t) {
    const double u = 1 - t;
    return u * u * u * p0 + 3 * u * u * t * p1 + 3 * u * t * t * p2 + t * t * t * p3;
  };
  double best_t = 0, best = 1e300;
  for (int i = 0; i <= 2'000'000; ++i) {
    const double t = i / 2'000'000.0;
    if (const double d = std::abs(b(x0, x1, x2, x3, t) - x); d < best) best = d, best_t = t;
  }
  return b(y0, y1, y2, y3, best_t);
}

TEST(ChoregrapheCurveTest, TwoKeysEaseInAndOutWithFlatEnds) {
  // First and last keys are flat: the segment is the smoothstep 3t^2 - 2t^3 between them.
  const auto keys = Keys({{10, 0.0}, {30, 40.0}});
  for (double f : {10.0, 15.0, 20.0, 25.0, 30.0}) {
    const double t = (f - 10) / 20;
    EXPECT_NEAR(CurveValueAt(keys, f), 40.0 * (3 * t * t - 2 * t * t * t), 1e-9) << f;
  }
  // Held before the first key and after the last.
  EXPECT_EQ(CurveValueAt(keys, 1), 0.0);
  EXPECT_EQ(CurveValueAt(keys, 90), 40.0);
}

TEST(ChoregrapheCurveTest, AMiddleKeyTakesTheSlopeAcrossItsNeighbours) {
  const auto keys = Keys({{0, 0.0}, {10, 10.0}, {20, 20.0}});
  // Slope 20/20 = 1 at the middle key; handles a third of each gap.
  EXPECT_NEAR(keys[1].left_dframe, -10.0 / 3, 1e-12);
  EXPECT_NEAR(keys[1].left_dvalue, -10.0 / 3, 1e-12);
  EXPECT_NEAR(keys[1].right_dvalue, 10.0 / 3, 1e-12);
  EXPECT_EQ(keys[0].right_dvalue, 0.0);  // the first key is flat
  // Frame 5 is t = 0.5 of P0 (0,0), P1 (3.33,0), P2 (6.67,6.67), P3 (10,10).
  EXPECT_NEAR(CurveValueAt(keys, 5), 0.375 * 20.0 / 3 + 0.125 * 10, 1e-9);
}

TEST(ChoregrapheCurveTest, ALocalExtremeIsFlat) {
  const auto keys = Keys({{0, 0.0}, {10, 10.0}, {20, 0.0}});
  EXPECT_EQ(keys[1].left_dvalue, 0.0);
  EXPECT_EQ(keys[1].right_dvalue, 0.0);
  EXPECT_NEAR(CurveValueAt(keys, 9), CurveValueAt(keys, 11), 1e-12);
  EXPECT_LT(CurveValueAt(keys, 9), 10.0);
}

TEST(ChoregrapheCurveTest, HandlesAreShortenedSoTheCurveDoesNotOvershoot) {
  // Across the neighbours the slope is 10.5 / 12; a third of the 2-frame gap on the right would
  // rise 0.583 past 10, above the next key's 10.5: the slope is cut to 0.75.
  const auto keys = Keys({{0, 0.0}, {10, 10.0}, {12, 10.5}});
  EXPECT_NEAR(keys[1].right_dvalue, 0.5, 1e-12);
  EXPECT_NEAR(keys[1].left_dvalue, -2.5, 1e-12);
  for (double f = 10; f <= 12; f += 0.25) EXPECT_LE(CurveValueAt(keys, f), 10.5 + 1e-12) << f;
}

TEST(ChoregrapheCurveTest, ExplicitBezierHandlesAreFollowed) {
  std::vector<CurveKey> keys = {{0, 0.0}, {20, 10.0}};
  keys[0].right = Handle::kBezier;
  keys[0].right_dframe = 5;  // a quarter of the gap: the abscissa is not linear in t
  keys[0].right_dvalue = 10;
  keys[1].left = Handle::kBezier;
  keys[1].left_dframe = -12;
  keys[1].left_dvalue = 0;
  ResolveAutoHandles(keys);
  for (double f : {3.0, 10.0, 17.0})
    EXPECT_NEAR(CurveValueAt(keys, f), BruteForce(0, 5, 8, 20, 0, 10, 10, 10, f), 1e-4) << f;
}

TEST(ChoregrapheCurveTest, LinearSidesMakeAStraightLineAndConstantAStep) {
  std::vector<CurveKey> keys = {{0, 0.0}, {10, 30.0}, {20, -10.0}};
  keys[0].right = keys[1].left = Handle::kLinear;
  keys[1].right = Handle::kConstant;
  ResolveAutoHandles(keys);
  EXPECT_NEAR(CurveValueAt(keys, 2.5), 7.5, 1e-9);
  EXPECT_NEAR(CurveValueAt(keys, 7), 21.0, 1e-9);
  EXPECT_EQ(CurveValueAt(keys, 15), 30.0);  // held until the next key
  EXPECT_EQ(CurveValueAt(keys, 20), -10.0);
}

}  // namespace
}  // namespace odori::space::choregraphe
