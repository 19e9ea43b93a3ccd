#include "server/space/choregraphe_curve.h"

#include <algorithm>
#include <cmath>

namespace odori::space::choregraphe {

void ResolveAutoHandles(std::span<CurveKey> keys) {
  constexpr double kAlpha = 1.0 / 3.0;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    CurveKey& key = keys[i];
    if (key.left != Handle::kAuto && key.right != Handle::kAuto) continue;
    const CurveKey* left = i > 0 ? &keys[i - 1] : nullptr;
    const CurveKey* right = i + 1 < keys.size() ? &keys[i + 1] : nullptr;
    const double left_frame = left ? left->frame : key.frame;
    const double right_frame = right ? right->frame : key.frame;
    double slope = 0.0;
    // Sloped only where the key lies strictly between its neighbours' values.
    if (left && right) {
      const double v = key.value, lv = left->value, rv = right->value;
      if ((v < rv || v < lv) && (v > rv || v > lv)) {
        slope = (rv - lv) / (right_frame - left_frame);
        // No overshoot: neither handle may rise past its neighbour's value.
        double height = kAlpha * (right_frame - key.frame) * slope;
        if (std::abs(height) > std::abs(rv - v)) slope *= (rv - v) / height;
        height = kAlpha * (key.frame - left_frame) * slope;
        if (std::abs(height) > std::abs(v - lv)) slope *= (v - lv) / height;
      }
    }
    if (key.left == Handle::kAuto) {
      key.left_dframe = -kAlpha * (key.frame - left_frame);
      key.left_dvalue = -kAlpha * slope * (key.frame - left_frame);
    }
    if (key.right == Handle::kAuto) {
      key.right_dframe = kAlpha * (right_frame - key.frame);
      key.right_dvalue = kAlpha * slope * (right_frame - key.frame);
    }
  }
}

namespace {

double Bezier(double p0, double p1, double p2, double p3, double t) {
  const double u = 1.0 - t;
  return u * u * u * p0 + 3.0 * u * u * t * p1 + 3.0 * u * t * t * p2 + t * t * t * p3;
}

}  // namespace

double SegmentValueAt(const CurveKey& from, const CurveKey& to, double frame) {
  if (from.right == Handle::kConstant || to.left == Handle::kConstant) return from.value;
  const double x0 = from.frame, x3 = to.frame, y0 = from.value, y3 = to.value;
  const double gap = x3 - x0;
  double x1 = x0 + gap / 3.0, y1 = y0 + (y3 - y0) / 3.0;
  double x2 = x3 - gap / 3.0, y2 = y3 - (y3 - y0) / 3.0;
  if (from.right != Handle::kLinear) {
    x1 = x0 + from.right_dframe;
    y1 = y0 + from.right_dvalue;
  }
  if (to.left != Handle::kLinear) {
    x2 = x3 + to.left_dframe;
    y2 = y3 + to.left_dvalue;
  }
  // Handles reaching past the other key would fold the curve back in time.
  x1 = std::clamp(x1, x0, x3);
  x2 = std::clamp(x2, x0, x3);
  double t = (frame - x0) / gap;
  const double tolerance = 1e-9 * gap;
  if (std::abs(x1 - (x0 + gap / 3.0)) > tolerance || std::abs(x2 - (x3 - gap / 3.0)) > tolerance) {
    // x(t) is not linear in t: find the parameter whose abscissa is the frame by bisection
    // (x(0) < frame < x(1), so a root lies between).
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 60 && hi - lo > 1e-12; ++i) {
      const double mid = 0.5 * (lo + hi);
      (Bezier(x0, x1, x2, x3, mid) < frame ? lo : hi) = mid;
    }
    t = 0.5 * (lo + hi);
  }
  return Bezier(y0, y1, y2, y3, t);
}

double CurveValueAt(std::span<const CurveKey> keys, double frame) {
  if (frame <= keys.front().frame) return keys.front().value;
  if (frame >= keys.back().frame) return keys.back().value;
  // The first key after the frame; the segment ends there.
  const auto next = std::upper_bound(keys.begin(), keys.end(), frame,
                                     [](double f, const CurveKey& k) { return f < k.frame; });
  const CurveKey& from = *(next - 1);
  if (from.frame == frame) return from.value;
  return SegmentValueAt(from, *next, frame);
}

}  // namespace odori::space::choregraphe
