#pragma once

#include <span>
#include <vector>

/// Choregraphe's motion curves: keys joined by cubic Bezier segments, as its timeline editor
/// draws them and its runtime sends them to ALMotion.angleInterpolationBezier.
namespace odori::space::choregraphe {

/// How one side of a key shapes the segment on that side.
enum class Handle {
  kAuto,      ///< no Tangent in the file: Choregraphe's automatic Bezier handle
  kBezier,    ///< an explicit handle at (key frame + dframe, key value + dvalue)
  kLinear,    ///< the handle points straight at the neighbouring key (a third of the way)
  kConstant,  ///< the segment holds the earlier key's value until the later key
};

/// A key of a curve: its frame, its value (the curve's unit) and a handle on each side.
struct CurveKey {
  double frame = 0.0;
  double value = 0.0;
  Handle left = Handle::kAuto;
  double left_dframe = 0.0;  ///< <= 0 for a left handle
  double left_dvalue = 0.0;
  Handle right = Handle::kAuto;
  double right_dframe = 0.0;  ///< >= 0 for a right handle
  double right_dvalue = 0.0;
};

/// Fills the kAuto handles the way Choregraphe's runtime does (libqicore's
/// rebuildBezierAutoTangents): each handle a third of the gap to its neighbouring key; the
/// slope that of the line through the two neighbours, flat at a local extreme (or beside an
/// equal neighbour) and at the first and last key, and reduced so that neither handle rises
/// past its neighbour's value (no overshoot). kAuto handles keep kAuto as their kind.
/// Precondition: frames strictly increase.
void ResolveAutoHandles(std::span<CurveKey> keys);

/// The curve's value at `frame`: a key's own value on a key, the first (last) key's value
/// before (after) the keys, else the segment's Bezier at the point whose abscissa is `frame`
/// (a constant side makes the segment a step; handles reaching past the segment's other key
/// are cut back to it). Precondition: keys non-empty, frames strictly increasing, handles
/// resolved.
double CurveValueAt(std::span<const CurveKey> keys, double frame);

/// The value on the segment from keys[i] to keys[i + 1] at a frame between them.
double SegmentValueAt(const CurveKey& from, const CurveKey& to, double frame);

}  // namespace odori::space::choregraphe
