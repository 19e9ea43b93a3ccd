#pragma once

#include <Eigen/Core>
#include <vector>

namespace odori::motion {

/// Samples of several joints on a uniform grid: column k is the configuration at t0 + k dt.
struct SampledMotion {
  double t0 = 0.0;
  double dt = 0.01;
  Eigen::MatrixXd values;  ///< joints x samples
  [[nodiscard]] Eigen::Index samples() const { return values.cols(); }
  [[nodiscard]] double time(Eigen::Index k) const { return t0 + static_cast<double>(k) * dt; }
};

/// How a motion is decomposed (second paper, section V-C, after Lee and Shin's hierarchical
/// B-splines): layer l is a uniform cubic B-spline with knot spacing coarse_spacing / 2^(l-1)
/// fitted to what the layers before it left; the last "layer" is the exact remainder, so all
/// layers together give back the input.
struct DecompositionOptions {
  int layers = 5;                ///< B-spline layers, before the remainder
  double coarse_spacing = 0.5;   ///< s, knot spacing of layer 1
  std::vector<double> keyposes;  ///< keypose times: sampled densely, velocity held at zero
  double dense_window = 0.1;     ///< s either side of a keypose where every sample is used
  int sparse_stride = 4;         ///< elsewhere, every n-th sample is used (Fig. 10)
  double keypose_velocity_weight = 1e3;
};

/// The layers evaluated on the input's grid: layers[l] has the same shape as the input. The
/// result has at most options.layers + 1 entries (fewer when finer knots would be closer than
/// two samples); the last is the remainder.
std::vector<Eigen::MatrixXd> DecomposeHierarchically(const SampledMotion& motion,
                                                     const DecompositionOptions& options);

}  // namespace odori::motion
