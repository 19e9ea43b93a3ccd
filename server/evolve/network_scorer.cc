#include "server/evolve/network_scorer.h"

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/check.h"
#include "server/evolve/posture_features.h"

namespace odori::evolve {
namespace {

class NetworkScorer final : public session::MachineScorer {
 public:
  NetworkScorer(FeatureExtractor features, std::size_t criteria, std::uint64_t seed, int members)
      : features_(std::move(features)), criteria_(criteria), seed_(seed), members_(members) {}

  // A scorer that has learned already: the ensemble saved by ToJson.
  NetworkScorer(FeatureExtractor features, std::size_t criteria, std::uint64_t seed,
                ScoreEnsemble ensemble)
      : features_(std::move(features)),
        criteria_(criteria),
        seed_(seed),
        members_(0),
        ensemble_(std::move(ensemble)) {}

  // The samples' features, gathered on the scorer's thread (they read the space), and the
  // ensemble trained on them.
  class NetworkLesson final : public Lesson {
   public:
    NetworkLesson(const NetworkScorer* owner, Eigen::MatrixXd x, Eigen::MatrixXd y)
        : owner_(owner),
          members_(owner->members_),
          seed_(owner->seed_),
          x_(std::move(x)),
          y_(std::move(y)) {}
    void Run() override {
      if (x_.rows() < 2) return;
      ensemble_.emplace(static_cast<int>(x_.cols()), static_cast<int>(y_.cols()), members_,
                        SessionNetworkSettings(seed_));
      ensemble_->Train(x_, y_);
    }
    const NetworkScorer* owner_;  ///< only to check that it comes back to its own scorer
    int members_;
    std::uint64_t seed_;
    Eigen::MatrixXd x_, y_;
    std::optional<ScoreEnsemble> ensemble_;
  };

  std::unique_ptr<Lesson> Prepare(const std::vector<session::Genome>& genomes,
                                  const std::vector<std::vector<double>>& targets) override {
    std::vector<const Eigen::VectorXd*> rows;
    std::vector<const std::vector<double>*> ys;
    for (std::size_t i = 0; i < genomes.size(); ++i)
      if (const Eigen::VectorXd* x = Features(genomes[i]);
          x && targets[i].size() == criteria_) {
        rows.push_back(x);
        ys.push_back(&targets[i]);
      }
    const auto n = static_cast<Eigen::Index>(rows.size());
    Eigen::MatrixXd x(n, rows.empty() ? 0 : rows.front()->size());
    Eigen::MatrixXd y(n, static_cast<Eigen::Index>(criteria_));
    for (Eigen::Index i = 0; i < n; ++i) {
      x.row(i) = rows[static_cast<std::size_t>(i)]->transpose();
      for (std::size_t c = 0; c < criteria_; ++c)
        y(i, static_cast<Eigen::Index>(c)) = (*ys[static_cast<std::size_t>(i)])[c];
    }
    return std::make_unique<NetworkLesson>(this, std::move(x), std::move(y));
  }

  void Adopt(Lesson& lesson) override {
    auto& mine = dynamic_cast<NetworkLesson&>(lesson);
    ODORI_CHECK(mine.owner_ == this);
    // Fewer than two usable samples teach nothing: what was learned before stays.
    if (mine.ensemble_) ensemble_ = std::move(mine.ensemble_);
    mine.ensemble_.reset();
  }

  [[nodiscard]] std::string ToJson() const override {
    if (!ensemble_) return {};
    return nlohmann::json{{"format", "odori-machine-evaluator"},
                          {"version", 1},
                          {"model", "ensemble of three-layer back-propagation networks"},
                          {"features", features_.Names()},
                          {"criteria", criteria_},
                          {"seed", seed_},
                          {"ensemble", nlohmann::json::parse(ensemble_->ToJson())}}
        .dump(1);
  }

  [[nodiscard]] std::optional<session::MachineEstimate> Estimate(
      const session::Genome& genome) const override {
    if (!ensemble_) return std::nullopt;
    const Eigen::VectorXd* x = Features(genome);
    if (!x) return std::nullopt;
    const Prediction p = ensemble_->Predict(*x);
    session::MachineEstimate e;
    e.mean.assign(p.mean.data(), p.mean.data() + p.mean.size());
    e.spread.assign(p.spread.data(), p.spread.data() + p.spread.size());
    return e;
  }

 private:
  // Features are a pure function of the genome: computed once each.
  const Eigen::VectorXd* Features(const session::Genome& genome) const {
    auto it = cache_.find(genome);
    if (it == cache_.end()) {
      auto f = features_.Of(genome);
      it = cache_.emplace(genome, f.ok() ? std::optional(f->AsVector()) : std::nullopt).first;
    }
    return it->second ? &*it->second : nullptr;
  }

  FeatureExtractor features_;
  std::size_t criteria_;
  std::uint64_t seed_;
  int members_;
  std::optional<ScoreEnsemble> ensemble_;
  mutable std::map<session::Genome, std::optional<Eigen::VectorXd>> cache_;
};

}  // namespace

NetworkSettings SessionNetworkSettings(std::uint64_t seed) {
  NetworkSettings s;
  s.hidden = 12;
  s.max_epochs = 400;
  s.patience = 30;
  s.batch = 16;
  s.seed = seed;
  return s;
}

Result<std::shared_ptr<session::MachineScorer>> MakeNetworkScorer(
    const space::DanceSpace& space, const robot::RobotModel& model, std::size_t criteria,
    std::uint64_t seed, int members) {
  ODORI_ASSIGN_OR_RETURN(features, FeatureExtractor::Create(space, model));
  return std::shared_ptr<session::MachineScorer>(
      std::make_shared<NetworkScorer>(std::move(features), criteria, seed, members));
}

Result<std::shared_ptr<session::MachineScorer>> RestoreNetworkScorer(const space::DanceSpace& space,
                                                                    const robot::RobotModel& model,
                                                                    const std::string& text) {
  using nlohmann::json;
  const json j = json::parse(text, nullptr, false);
  if (!j.is_object() || !j.contains("format") || j["format"] != "odori-machine-evaluator")
    return Error{"machine evaluator", "is not an odori machine evaluator"};
  if (!j.contains("criteria") || !j["criteria"].is_number_unsigned() || !j.contains("seed") ||
      !j["seed"].is_number_unsigned() || !j.contains("ensemble"))
    return Error{"machine evaluator", "needs criteria, seed and ensemble"};
  ODORI_ASSIGN_OR_RETURN(features, FeatureExtractor::Create(space, model));
  ODORI_ASSIGN_OR_RETURN(ensemble, ScoreEnsemble::FromJson(j["ensemble"].dump()));
  const auto criteria = j["criteria"].get<std::size_t>();
  if (ensemble.outputs() != static_cast<int>(criteria))
    return Error{"machine evaluator", "predicts " + std::to_string(ensemble.outputs()) +
                                          " scores, not the " + std::to_string(criteria) +
                                          " criteria it names"};
  if (j.contains("features") && j["features"] != json(features.Names()))
    return Error{"machine evaluator", "was trained on other features than this space gives"};
  return std::shared_ptr<session::MachineScorer>(std::make_shared<NetworkScorer>(
      std::move(features), criteria, j["seed"].get<std::uint64_t>(), std::move(ensemble)));
}

Result<std::shared_ptr<session::MachineScorer>> ScorerForSession(
    const space::DanceSpace& space, const robot::RobotModel& model,
    const session::SessionConfig& config) {
  if (!config.machine.enabled) return std::shared_ptr<session::MachineScorer>();
  // Criteria default to the paper's two when the configuration names none.
  const std::size_t criteria = config.criteria.empty() ? 2 : config.criteria.size();
  return MakeNetworkScorer(space, model, criteria, config.seed ^ 0x6d616368696e65ull);
}

}  // namespace odori::evolve
