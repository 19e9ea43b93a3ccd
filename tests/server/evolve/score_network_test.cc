#include "server/evolve/score_network.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "server/session/random.h"

namespace odori::evolve {
namespace {

// 400 samples of a smooth function of two inputs, plus a second output on another scale.
void Samples(Eigen::MatrixXd* x, Eigen::MatrixXd* y, int n = 400, std::uint64_t seed = 9) {
  session::Random random(seed);
  x->resize(n, 2);
  y->resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * random.Unit() - 1.0, b = 2.0 * random.Unit() - 1.0;
    (*x)(i, 0) = a;
    (*x)(i, 1) = b;
    (*y)(i, 0) = std::sin(2.0 * a) + 0.5 * b * b;
    (*y)(i, 1) = 5.0 + 3.0 * a * b;  // a score-like output
  }
}

TEST(ScoreNetwork, LearnsASmoothFunction) {
  Eigen::MatrixXd x, y;
  Samples(&x, &y);
  ScoreNetwork net(2, 2);
  const TrainReport r = net.Train(x, y);
  EXPECT_LT(r.holdout_rmse, 0.06) << "after " << r.epochs << " epochs";
  EXPECT_LT(r.train_rmse, 0.06);
  // Fresh points inside the training range.
  Eigen::MatrixXd tx, ty;
  Samples(&tx, &ty, 100, 77);
  double se = 0.0;
  for (int i = 0; i < tx.rows(); ++i)
    se += (net.Predict(tx.row(i).transpose()) - ty.row(i).transpose()).squaredNorm();
  EXPECT_LT(std::sqrt(se / (2.0 * tx.rows())), 0.08);
}

TEST(ScoreNetwork, TrainingIsDeterministicBySeedAndSurvivesSaving) {
  Eigen::MatrixXd x, y;
  Samples(&x, &y, 120);
  NetworkSettings s;
  s.max_epochs = 100;
  ScoreNetwork a(2, 2, s), b(2, 2, s);
  a.Train(x, y);
  b.Train(x, y);
  const Eigen::Vector2d probe(0.3, -0.4);
  EXPECT_EQ(a.Predict(probe), b.Predict(probe));  // bit for bit
  s.seed = 2;
  ScoreNetwork c(2, 2, s);
  c.Train(x, y);
  EXPECT_NE(a.Predict(probe), c.Predict(probe));
  auto restored = ScoreNetwork::FromJson(a.ToJson());
  ASSERT_TRUE(restored.ok()) << restored.error().ToString();
  EXPECT_LT((restored->Predict(probe) - a.Predict(probe)).norm(), 1e-12);
  EXPECT_FALSE(ScoreNetwork::FromJson("{\"format\":\"something else\"}").ok());
  EXPECT_FALSE(ScoreNetwork::FromJson("not json").ok());
}

TEST(ScoreEnsemble, IsLessSureFarFromItsData) {
  Eigen::MatrixXd x, y;
  Samples(&x, &y, 200);
  NetworkSettings s;
  s.max_epochs = 300;
  ScoreEnsemble ensemble(2, 2, 5, s);
  ensemble.Train(x, y);
  const Prediction near = ensemble.Predict(Eigen::Vector2d(0.1, 0.2));
  const Prediction far = ensemble.Predict(Eigen::Vector2d(4.0, -4.0));
  EXPECT_GT(far.spread.sum(), 3.0 * near.spread.sum());
  EXPECT_NEAR(near.mean[1], 5.0 + 3.0 * 0.1 * 0.2, 0.15);
}

TEST(ScoreEnsemble, MembersTrainedTogetherAreEachWhatTheyWouldBeAlone) {
  // The ensemble trains its members on several threads; each must still be exactly the network
  // its own seed gives, in its place.
  Eigen::MatrixXd x, y;
  Samples(&x, &y, 60);
  NetworkSettings s;
  s.max_epochs = 40;
  s.seed = 17;
  ScoreEnsemble ensemble(2, 2, 5, s);
  const std::vector<TrainReport> reports = ensemble.Train(x, y);
  ASSERT_EQ(reports.size(), 5u);
  const nlohmann::json members = nlohmann::json::parse(ensemble.ToJson())["members"];
  for (int m = 0; m < 5; ++m) {
    NetworkSettings alone = s;
    alone.seed = s.seed * 1000003u + static_cast<std::uint64_t>(m);
    ScoreNetwork n(2, 2, alone);
    const TrainReport r = n.Train(x, y);
    EXPECT_EQ(r.epochs, reports[static_cast<std::size_t>(m)].epochs) << "member " << m;
    EXPECT_EQ(r.holdout_rmse, reports[static_cast<std::size_t>(m)].holdout_rmse) << "member " << m;
    EXPECT_EQ(nlohmann::json::parse(n.ToJson()), members[static_cast<std::size_t>(m)])
        << "member " << m;
  }
}

}  // namespace
}  // namespace odori::evolve
