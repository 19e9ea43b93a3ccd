#include "server/evolve/score_network.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>
#include <thread>

#include "common/check.h"
#include "server/session/random.h"

namespace odori::evolve {
namespace {

using nlohmann::json;

void Shuffle(std::vector<Eigen::Index>* v, session::Random* random) {
  for (std::size_t i = v->size(); i > 1; --i) std::swap((*v)[i - 1], (*v)[random->Below(i)]);
}

json ToJsonMatrix(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

Eigen::MatrixXd FromJsonMatrix(const json& j, Eigen::Index rows, Eigen::Index cols) {
  if (!j.is_array() || static_cast<Eigen::Index>(j.size()) != rows)
    throw std::runtime_error("matrix rows");
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const json& row = j[static_cast<std::size_t>(r)];
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != cols)
      throw std::runtime_error("matrix columns");
    for (Eigen::Index c = 0; c < cols; ++c)
      m(r, c) = row[static_cast<std::size_t>(c)].get<double>();
  }
  return m;
}

}  // namespace

ScoreNetwork::ScoreNetwork(int inputs, int outputs, NetworkSettings settings)
    : settings_(settings),
      w1_(Eigen::MatrixXd::Zero(settings.hidden, inputs)),
      w2_(Eigen::MatrixXd::Zero(outputs, settings.hidden)),
      b1_(Eigen::VectorXd::Zero(settings.hidden)),
      b2_(Eigen::VectorXd::Zero(outputs)),
      x_mean_(Eigen::VectorXd::Zero(inputs)),
      x_scale_(Eigen::VectorXd::Ones(inputs)),
      y_mean_(Eigen::VectorXd::Zero(outputs)),
      y_scale_(Eigen::VectorXd::Ones(outputs)) {
  ODORI_CHECK(inputs > 0 && outputs > 0 && settings.hidden > 0);
}

Eigen::MatrixXd ScoreNetwork::Forward(const Eigen::MatrixXd& xs, Eigen::MatrixXd* hidden) const {
  // xs: standardised samples as columns.
  Eigen::MatrixXd h = ((w1_ * xs).colwise() + b1_).array().tanh().matrix();
  Eigen::MatrixXd out = (w2_ * h).colwise() + b2_;
  if (hidden) *hidden = std::move(h);
  return out;
}

double ScoreNetwork::Rmse(const Eigen::MatrixXd& xs, const Eigen::MatrixXd& ys) const {
  if (xs.cols() == 0) return 0.0;
  // In the targets' own units.
  const Eigen::MatrixXd err = (Forward(xs, nullptr) - ys).array().colwise() * y_scale_.array();
  return std::sqrt(err.squaredNorm() / static_cast<double>(err.size()));
}

TrainReport ScoreNetwork::Train(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  ODORI_CHECK(x.rows() == y.rows() && x.rows() >= 2 && x.cols() == inputs() &&
              y.cols() == outputs());
  session::Random random(settings_.seed);
  // Standardise with the statistics of all samples.
  x_mean_ = x.colwise().mean().transpose();
  y_mean_ = y.colwise().mean().transpose();
  auto scale = [](const Eigen::MatrixXd& m, const Eigen::VectorXd& mean) {
    Eigen::VectorXd s =
        ((m.rowwise() - mean.transpose()).array().square().colwise().mean()).sqrt().transpose();
    for (Eigen::Index i = 0; i < s.size(); ++i)
      if (!(s[i] > 1e-12)) s[i] = 1.0;
    return s;
  };
  x_scale_ = scale(x, x_mean_);
  y_scale_ = scale(y, y_mean_);
  const Eigen::MatrixXd xs =
      ((x.rowwise() - x_mean_.transpose()).array().rowwise() / x_scale_.transpose().array())
          .matrix()
          .transpose();
  const Eigen::MatrixXd ys =
      ((y.rowwise() - y_mean_.transpose()).array().rowwise() / y_scale_.transpose().array())
          .matrix()
          .transpose();

  // Held-out part: a seeded shuffle of the samples.
  std::vector<Eigen::Index> order(static_cast<std::size_t>(x.rows()));
  std::iota(order.begin(), order.end(), 0);
  Shuffle(&order, &random);
  std::size_t held =
      static_cast<std::size_t>(settings_.holdout * static_cast<double>(order.size()));
  if (order.size() - held < 2) held = 0;
  const std::vector<Eigen::Index> held_rows(order.begin(), order.begin() + static_cast<long>(held));
  std::vector<Eigen::Index> train_rows(order.begin() + static_cast<long>(held), order.end());
  auto columns = [](const Eigen::MatrixXd& m, const std::vector<Eigen::Index>& cols) {
    Eigen::MatrixXd out(m.rows(), static_cast<Eigen::Index>(cols.size()));
    for (std::size_t i = 0; i < cols.size(); ++i)
      out.col(static_cast<Eigen::Index>(i)) = m.col(cols[i]);
    return out;
  };
  const Eigen::MatrixXd hx = columns(xs, held_rows), hy = columns(ys, held_rows);
  const Eigen::MatrixXd tx = columns(xs, train_rows), ty = columns(ys, train_rows);

  // Xavier-uniform initial weights from the seed.
  auto init = [&](Eigen::MatrixXd* w) {
    const double limit = std::sqrt(6.0 / static_cast<double>(w->rows() + w->cols()));
    for (Eigen::Index i = 0; i < w->size(); ++i) w->data()[i] = (2.0 * random.Unit() - 1.0) * limit;
  };
  init(&w1_);
  init(&w2_);
  b1_.setZero();
  b2_.setZero();
  Eigen::MatrixXd v_w1 = Eigen::MatrixXd::Zero(w1_.rows(), w1_.cols());
  Eigen::MatrixXd v_w2 = Eigen::MatrixXd::Zero(w2_.rows(), w2_.cols());
  Eigen::VectorXd v_b1 = Eigen::VectorXd::Zero(b1_.size()),
                  v_b2 = Eigen::VectorXd::Zero(b2_.size());

  TrainReport report;
  const bool use_holdout = hx.cols() > 0;
  double best = use_holdout ? Rmse(hx, hy) : Rmse(tx, ty);
  auto best_w1 = w1_, best_w2 = w2_;
  auto best_b1 = b1_, best_b2 = b2_;
  std::vector<Eigen::Index> batch_order(static_cast<std::size_t>(tx.cols()));
  std::iota(batch_order.begin(), batch_order.end(), 0);
  const double lr = settings_.learning_rate, mu = settings_.momentum;
  int since_best = 0;
  for (int epoch = 1; epoch <= settings_.max_epochs; ++epoch) {
    Shuffle(&batch_order, &random);
    for (std::size_t from = 0; from < batch_order.size();
         from += static_cast<std::size_t>(settings_.batch)) {
      const std::size_t to =
          std::min(batch_order.size(), from + static_cast<std::size_t>(settings_.batch));
      Eigen::MatrixXd bx(tx.rows(), static_cast<Eigen::Index>(to - from));
      Eigen::MatrixXd by(ty.rows(), static_cast<Eigen::Index>(to - from));
      for (std::size_t i = from; i < to; ++i) {
        bx.col(static_cast<Eigen::Index>(i - from)) = tx.col(batch_order[i]);
        by.col(static_cast<Eigen::Index>(i - from)) = ty.col(batch_order[i]);
      }
      // Back-propagation of the mean squared error.
      Eigen::MatrixXd h;
      const Eigen::MatrixXd out = Forward(bx, &h);
      const double n = static_cast<double>(bx.cols());
      const Eigen::MatrixXd d_out = (out - by) / n;
      const Eigen::MatrixXd d_hidden =
          ((w2_.transpose() * d_out).array() * (1.0 - h.array().square())).matrix();
      v_w2 = mu * v_w2 - lr * (d_out * h.transpose() + settings_.l2 * w2_);
      v_b2 = mu * v_b2 - lr * d_out.rowwise().sum();
      v_w1 = mu * v_w1 - lr * (d_hidden * bx.transpose() + settings_.l2 * w1_);
      v_b1 = mu * v_b1 - lr * d_hidden.rowwise().sum();
      w2_ += v_w2;
      b2_ += v_b2;
      w1_ += v_w1;
      b1_ += v_b1;
    }
    report.epochs = epoch;
    const double err = use_holdout ? Rmse(hx, hy) : Rmse(tx, ty);
    if (err < best) {
      best = err;
      best_w1 = w1_;
      best_w2 = w2_;
      best_b1 = b1_;
      best_b2 = b2_;
      report.best_epoch = epoch;
      since_best = 0;
    } else if (++since_best >= settings_.patience) {
      break;
    }
  }
  w1_ = best_w1;
  w2_ = best_w2;
  b1_ = best_b1;
  b2_ = best_b2;
  report.train_rmse = Rmse(tx, ty);
  report.holdout_rmse = use_holdout ? Rmse(hx, hy) : report.train_rmse;
  return report;
}

Eigen::VectorXd ScoreNetwork::Predict(const Eigen::VectorXd& x) const {
  ODORI_CHECK(x.size() == inputs());
  const Eigen::VectorXd xs = (x - x_mean_).cwiseQuotient(x_scale_);
  const Eigen::VectorXd out = Forward(xs, nullptr).col(0);
  return out.cwiseProduct(y_scale_) + y_mean_;
}

std::string ScoreNetwork::ToJson() const {
  auto vec = [](const Eigen::VectorXd& v) {
    return std::vector<double>(v.data(), v.data() + v.size());
  };
  return json{{"format", "odori-score-network"},
              {"version", 1},
              {"inputs", inputs()},
              {"outputs", outputs()},
              {"hidden", settings_.hidden},
              {"seed", settings_.seed},
              {"w1", ToJsonMatrix(w1_)},
              {"w2", ToJsonMatrix(w2_)},
              {"b1", vec(b1_)},
              {"b2", vec(b2_)},
              {"x_mean", vec(x_mean_)},
              {"x_scale", vec(x_scale_)},
              {"y_mean", vec(y_mean_)},
              {"y_scale", vec(y_scale_)}}
      .dump();
}

Result<ScoreNetwork> ScoreNetwork::FromJson(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  if (!j.is_object() || j.value("format", "") != "odori-score-network")
    return Error{"score network", "is not an odori score network"};
  try {
    NetworkSettings s;
    s.hidden = j.at("hidden").get<int>();
    s.seed = j.at("seed").get<std::uint64_t>();
    const int in = j.at("inputs").get<int>(), out = j.at("outputs").get<int>();
    if (in <= 0 || out <= 0 || s.hidden <= 0)
      return Error{"score network", "widths must be positive"};
    ScoreNetwork n(in, out, s);
    n.w1_ = FromJsonMatrix(j.at("w1"), s.hidden, in);
    n.w2_ = FromJsonMatrix(j.at("w2"), out, s.hidden);
    auto vec = [&](const char* key, Eigen::Index size) {
      const auto v = j.at(key).get<std::vector<double>>();
      if (static_cast<Eigen::Index>(v.size()) != size) throw std::runtime_error(key);
      return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), size));
    };
    n.b1_ = vec("b1", s.hidden);
    n.b2_ = vec("b2", out);
    n.x_mean_ = vec("x_mean", in);
    n.x_scale_ = vec("x_scale", in);
    n.y_mean_ = vec("y_mean", out);
    n.y_scale_ = vec("y_scale", out);
    return n;
  } catch (const std::exception& e) {
    return Error{"score network", std::string("is unreadable: ") + e.what()};
  }
}

ScoreEnsemble::ScoreEnsemble(int inputs, int outputs, int members, NetworkSettings settings) {
  ODORI_CHECK(members >= 1);
  for (int m = 0; m < members; ++m) {
    NetworkSettings s = settings;
    s.seed = settings.seed * 1000003u + static_cast<std::uint64_t>(m);
    members_.emplace_back(inputs, outputs, s);
  }
}

std::vector<TrainReport> ScoreEnsemble::Train(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  // Members share nothing but the data, and each draws from its own seed, so training them on
  // several cores gives bit for bit what training them in turn does, in a fraction of the time
  // the session waits.
  std::vector<TrainReport> reports(members_.size());
  const std::size_t threads = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1,
                                                      members_.size());
  auto train = [&](std::size_t first) {
    for (std::size_t m = first; m < members_.size(); m += threads)
      reports[m] = members_[m].Train(x, y);
  };
  std::vector<std::jthread> helpers;
  for (std::size_t t = 1; t < threads; ++t) helpers.emplace_back(train, t);
  train(0);
  helpers.clear();  // joins them: every report is written before it is returned
  return reports;
}

std::string ScoreEnsemble::ToJson() const {
  json members = json::array();
  for (const ScoreNetwork& n : members_) members.push_back(json::parse(n.ToJson()));
  return json{{"format", "odori-score-ensemble"}, {"version", 1}, {"members", members}}.dump();
}

Result<ScoreEnsemble> ScoreEnsemble::FromJson(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  if (!j.is_object() || !j.contains("format") || j["format"] != "odori-score-ensemble")
    return Error{"score ensemble", "is not an odori score ensemble"};
  if (!j.contains("members") || !j["members"].is_array() || j["members"].empty())
    return Error{"score ensemble", "members must be a non-empty array"};
  std::vector<ScoreNetwork> members;
  for (std::size_t m = 0; m < j["members"].size(); ++m) {
    auto n = ScoreNetwork::FromJson(j["members"][m].dump());
    if (!n.ok()) return Error{"score ensemble member " + std::to_string(m), n.error().message};
    if (!members.empty() &&
        (n->inputs() != members.front().inputs() || n->outputs() != members.front().outputs()))
      return Error{"score ensemble member " + std::to_string(m),
                   "has other widths than the first member"};
    members.push_back(std::move(*n));
  }
  return ScoreEnsemble(std::move(members));
}

Prediction ScoreEnsemble::Predict(const Eigen::VectorXd& x) const {
  Eigen::MatrixXd all(members_.front().outputs(), static_cast<Eigen::Index>(members_.size()));
  for (std::size_t m = 0; m < members_.size(); ++m)
    all.col(static_cast<Eigen::Index>(m)) = members_[m].Predict(x);
  Prediction p;
  p.mean = all.rowwise().mean();
  p.spread = ((all.colwise() - p.mean).array().square().rowwise().mean()).sqrt().matrix();
  return p;
}

}  // namespace odori::evolve
