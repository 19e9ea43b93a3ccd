#include "sim/motion/hierarchical_bspline.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

namespace odori::motion {
namespace {

// Uniform cubic B-spline basis: weights of the four control points around normalised time u,
// and of their derivatives (per unit u). Control point c_j sits at knot j - 1.
struct Basis {
  Eigen::Index first = 0;  // index of the first of the four control points
  double w[4] = {0, 0, 0, 0};
  double dw[4] = {0, 0, 0, 0};
};

Basis BasisAt(double u, Eigen::Index controls) {
  Basis b;
  const Eigen::Index cell =
      std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::floor(u)), 0, controls - 4);
  const double f = std::clamp(u - static_cast<double>(cell), 0.0, 1.0);
  const double f2 = f * f, f3 = f2 * f, g = 1 - f;
  b.first = cell;
  b.w[0] = g * g * g / 6;
  b.w[1] = (3 * f3 - 6 * f2 + 4) / 6;
  b.w[2] = (-3 * f3 + 3 * f2 + 3 * f + 1) / 6;
  b.w[3] = f3 / 6;
  b.dw[0] = -g * g / 2;
  b.dw[1] = (9 * f2 - 12 * f) / 6;
  b.dw[2] = (-9 * f2 + 6 * f + 3) / 6;
  b.dw[3] = f2 / 2;
  return b;
}

// Which samples the fit uses, and with what weight: all near keyposes, every stride-th elsewhere.
std::vector<double> SampleWeights(const SampledMotion& m, const DecompositionOptions& o) {
  std::vector<double> w(static_cast<std::size_t>(m.samples()), 0.0);
  for (Eigen::Index k = 0; k < m.samples(); k += std::max(1, o.sparse_stride)) w[k] = 1.0;
  w.back() = 1.0;
  for (double t : o.keyposes) {
    const auto from = static_cast<Eigen::Index>(std::ceil((t - o.dense_window - m.t0) / m.dt));
    const auto to = static_cast<Eigen::Index>(std::floor((t + o.dense_window - m.t0) / m.dt));
    for (Eigen::Index k = std::max<Eigen::Index>(0, from); k <= std::min(to, m.samples() - 1); ++k)
      w[k] = 1.0;
  }
  return w;
}

}  // namespace

std::vector<Eigen::MatrixXd> DecomposeHierarchically(const SampledMotion& motion,
                                                     const DecompositionOptions& options) {
  std::vector<Eigen::MatrixXd> layers;
  Eigen::MatrixXd residual = motion.values;
  if (motion.samples() < 2) {
    layers.push_back(residual);
    return layers;
  }
  const double duration = motion.dt * static_cast<double>(motion.samples() - 1);
  const std::vector<double> weights = SampleWeights(motion, options);
  double spacing = options.coarse_spacing;
  for (int l = 0; l < options.layers && spacing >= 2 * motion.dt; ++l, spacing /= 2) {
    const auto cells = static_cast<Eigen::Index>(std::ceil(duration / spacing - 1e-9));
    const Eigen::Index controls = std::max<Eigen::Index>(cells, 1) + 3;
    // Normal equations of the weighted fit, the keypose velocity rows and a faint second
    // difference penalty that keeps control points without samples determined.
    std::vector<Eigen::Triplet<double>> entries;
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(controls, residual.rows());
    auto add_row = [&](const Basis& b, const double* w, double weight, const Eigen::VectorXd* y) {
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j)
          entries.emplace_back(b.first + i, b.first + j, weight * w[i] * w[j]);
        if (y) rhs.row(b.first + i) += weight * w[i] * y->transpose();
      }
    };
    for (Eigen::Index k = 0; k < motion.samples(); ++k) {
      if (weights[k] == 0.0) continue;
      const Eigen::VectorXd y = residual.col(k);
      const Basis b = BasisAt(static_cast<double>(k) * motion.dt / spacing, controls);
      add_row(b, b.w, weights[k], &y);
    }
    for (double t : options.keyposes) {
      const Basis b = BasisAt((t - motion.t0) / spacing, controls);
      add_row(b, b.dw, options.keypose_velocity_weight, nullptr);
    }
    const double smooth = 1e-6;
    for (Eigen::Index c = 0; c + 2 < controls; ++c) {
      const double d[3] = {1, -2, 1};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) entries.emplace_back(c + i, c + j, smooth * d[i] * d[j]);
    }
    Eigen::SparseMatrix<double> normal(controls, controls);
    normal.setFromTriplets(entries.begin(), entries.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(normal);
    const Eigen::MatrixXd control_points = solver.solve(rhs);  // controls x joints
    Eigen::MatrixXd layer(residual.rows(), residual.cols());
    for (Eigen::Index k = 0; k < motion.samples(); ++k) {
      const Basis b = BasisAt(static_cast<double>(k) * motion.dt / spacing, controls);
      Eigen::VectorXd v = Eigen::VectorXd::Zero(residual.rows());
      for (int i = 0; i < 4; ++i) v += b.w[i] * control_points.row(b.first + i).transpose();
      layer.col(k) = v;
    }
    residual -= layer;
    layers.push_back(std::move(layer));
  }
  layers.push_back(std::move(residual));
  return layers;
}

}  // namespace odori::motion
