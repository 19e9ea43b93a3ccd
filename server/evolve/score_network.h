#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "common/result.h"

namespace odori::evolve {

struct NetworkSettings {
  int hidden = 16;              ///< units in the hidden layer
  double learning_rate = 0.05;  ///< SGD step
  double momentum = 0.9;
  double l2 = 1e-4;  ///< weight decay
  int batch = 16;    ///< mini-batch size
  int max_epochs = 2000;
  double holdout = 0.2;  ///< share of the samples kept out of training, for stopping
  int patience = 50;     ///< epochs without a better held-out error before stopping
  std::uint64_t seed = 1;
};

/// What one training did.
struct TrainReport {
  int epochs = 0;             ///< epochs run
  int best_epoch = 0;         ///< the epoch whose weights were kept
  double train_rmse = 0.0;    ///< on the training part, with the kept weights
  double holdout_rmse = 0.0;  ///< on the held-out part (the training part's when too few)
};

/// The paper's back-propagation network: three layers (inputs, one tanh hidden layer, linear
/// outputs), trained by mini-batch gradient descent with momentum on squared error, stopped
/// early on a held-out part and keeping the weights that did best there. Inputs and outputs
/// are standardised inside, so callers pass raw features and scores. Deterministic by seed.
class ScoreNetwork {
 public:
  ScoreNetwork(int inputs, int outputs, NetworkSettings settings = {});

  /// Trains from scratch on samples x (rows) with targets y (rows). Precondition: x and y have
  /// the same number of rows (at least 2) and the network's widths.
  TrainReport Train(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y);
  [[nodiscard]] Eigen::VectorXd Predict(const Eigen::VectorXd& x) const;

  /// The whole network as JSON, and back (Error naming what is wrong).
  [[nodiscard]] std::string ToJson() const;
  static Result<ScoreNetwork> FromJson(const std::string& text);

  [[nodiscard]] int inputs() const { return static_cast<int>(w1_.cols()); }
  [[nodiscard]] int outputs() const { return static_cast<int>(w2_.rows()); }

 private:
  [[nodiscard]] Eigen::MatrixXd Forward(const Eigen::MatrixXd& xs, Eigen::MatrixXd* hidden) const;
  [[nodiscard]] double Rmse(const Eigen::MatrixXd& xs, const Eigen::MatrixXd& ys) const;

  NetworkSettings settings_;
  Eigen::MatrixXd w1_, w2_;  ///< hidden x inputs, outputs x hidden
  Eigen::VectorXd b1_, b2_;
  Eigen::VectorXd x_mean_, x_scale_, y_mean_, y_scale_;
};

/// A prediction with its uncertainty.
struct Prediction {
  Eigen::VectorXd mean;
  Eigen::VectorXd spread;  ///< standard deviation across the ensemble's members
};

/// Several networks trained from different seeds (and different held-out parts): their spread
/// says where the data does not pin the answer down.
class ScoreEnsemble {
 public:
  ScoreEnsemble(int inputs, int outputs, int members = 5, NetworkSettings settings = {});
  std::vector<TrainReport> Train(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y);
  [[nodiscard]] Prediction Predict(const Eigen::VectorXd& x) const;
  [[nodiscard]] int inputs() const { return members_.front().inputs(); }
  [[nodiscard]] int outputs() const { return members_.front().outputs(); }

  /// Every member's weights and normalisation, as JSON; FromJson gives back an ensemble that
  /// predicts exactly the same. Error naming what is wrong with a text that is not one.
  [[nodiscard]] std::string ToJson() const;
  static Result<ScoreEnsemble> FromJson(const std::string& text);

 private:
  explicit ScoreEnsemble(std::vector<ScoreNetwork> members) : members_(std::move(members)) {}
  std::vector<ScoreNetwork> members_;
};

}  // namespace odori::evolve
