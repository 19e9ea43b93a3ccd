// Human load of interactive evolution: how many human ratings it takes until the best posture
// found reaches a target true score, for plain interactive evolution (humans score every
// candidate) and for the semi-interactive mode (the machine evaluator chooses each generation
// from larger pools bred several generations ahead on its estimates, and scores what it can),
// on the same seeds. The target is, per seed, `progress` of the way from the base posture's
// true score to the best any candidate can have ("possible"). Each session runs `generations`
// and, if it has not reached the target by then, on until it does, to at most `longest`
// generations (the operator closes it once it has); a session that never reaches it counts
// with every rating it used, so that the count is a lower bound (marked ">"). Also: the best
// true score each mode found in the first `generations`, the best the semi-interactive one had
// found once it had spent the plain session's human budget of those, and the machine's
// prediction error (RMSE) against the panel's trimmed mean, by generation.
//
// The humans are simulated evaluators (pseudo-IEC users) that score over the real protocol
// against the real `odori serve`: a hidden taste that is smooth in the joint values (retention
// likes closeness to the learned elements, innovation a hidden imagined ideal per limb; each
// graded over the whole scale by how much of the space lies farther away), personal bias, noise,
// fatigue. Also printed: the simulated panel's own agreement, by the statistic the machine's
// trust is measured with. Target: at least 8x fewer human ratings for the same final quality.
//
//   human_load_bench [--seeds N] [--population N] [--generations N] [--longest N] [--panel N]
//                    [--min-share X] [--pool N] [--ahead N] [--progress X]
//                    [--reliability low|medium|high|all] [--ablations on|off|2,4]
//                    [--first-seed N]
//                    [--indistinct vary|vary_and_floor|none] [--trust-items N]
//                    [--elite people|fittest] [--screen N] [--trust-on fitness|criteria]
//                    [--vary-first on|off] [--full-when-trusted on|off] [--jobs N]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench/censored_statistics.h"
#include "bench/child_process.h"
#include "clients/bots/bot_panel.h"
#include "clients/bots/space_coordinates.h"
#include "clients/cli/protocol_client.h"
#include "server/session/panel_agreement.h"
#include "server/space/sqlite_store.h"

namespace {

using nlohmann::json;
using odori::bots::CoordinatesOf;
using odori::bots::ElementCoordinates;
using odori::bots::Taste;

constexpr const char* kOperatorToken = "bench-operator-token-0123456789abcdef";

struct Settings {
  int seeds = 10;
  int population = 20;
  int generations = 24;
  /// A session that has not reached the target after `generations` goes on, to at most this
  /// many, so that the ratings it needed are counted rather than bounded.
  int longest = 96;
  int panel = 3;
  double min_share = 0.1;
  int pool = 4;
  int ahead = 8;  ///< generations bred on the machine's estimates before each one people see
  /// The target: this share of the way from the base posture's true score to the best possible.
  double progress = 0.5;
  /// The simulated panel's reliability: low, medium, high or all (each in turn).
  std::string reliability = "medium";
  /// Also run the semi-interactive mode with each of its parts switched off in turn (by number
  /// in kAblations, from 1; empty: none).
  std::vector<int> ablations;
  int first_seed = 1;  ///< the seeds run are first_seed .. first_seed + seeds - 1
  /// The machine's settings for a panel that cannot tell candidates apart, as session.create
  /// takes them (the server's defaults unless given).
  std::string indistinct = "vary";
  int trust_items = 30;
  std::string elite = "people";
  int screen = 16;
  std::string trust_on = "fitness";
  bool vary_first = true;
  bool full_when_trusted = true;
  /// Seeds run at once against the one server (their figures do not depend on it).
  int jobs = 4;
};

// The semi-interactive mode with one part switched off: where its gain comes from.
struct Ablation {
  const char* name;
  void (*apply)(Settings*);
};
const Ablation kAblations[] = {
    {"without breeding ahead", [](Settings* s) { s->ahead = 0; }},
    {"without choosing from a larger pool", [](Settings* s) { s->pool = 1; }},
    {"without machine scoring (people score all)", [](Settings* s) { s->min_share = 1.0; }},
    {"without varied generations after an indistinct panel (nor screening)",
     [](Settings* s) { s->indistinct = "none"; }},
    {"without screening far children by the machine", [](Settings* s) { s->screen = 0; }},
    {"without judging trust on 30 candidates (six generations)",
     [](Settings* s) { s->trust_items = 0; }},
    {"without people's elite (the fittest scored)", [](Settings* s) { s->elite = "fittest"; }},
    {"without judging trust on fitness (on every criterion alone)",
     [](Settings* s) { s->trust_on = "criteria"; }},
    {"without varying the first bred generations", [](Settings* s) { s->vary_first = false; }},
    {"without full-size varied generations when trusted",
     [](Settings* s) { s->full_when_trusted = false; }},
};

bool Ablated(const Settings& s, std::size_t a) {
  return std::find(s.ablations.begin(), s.ablations.end(), static_cast<int>(a) + 1) !=
         s.ablations.end();
}

// --ablations: on (all), off (none) or the numbers of some, as 2,4.
bool AblationsOf(const std::string& text, std::vector<int>* out) {
  out->clear();
  if (text == "off") return true;
  const int count = static_cast<int>(std::size(kAblations));
  if (text == "on") {
    for (int a = 1; a <= count; ++a) out->push_back(a);
    return true;
  }
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string number = text.substr(at, comma - at);
    if (number.empty() || number.find_first_not_of("0123456789") != std::string::npos) return false;
    const int a = std::atoi(number.c_str());
    if (a < 1 || a > count) return false;
    out->push_back(a);
    at = comma + 1;
  }
  return true;
}

// A level of panel reliability: the ICC(2,1) the panel is calibrated to on varied postures,
// and how far its members depart from the panel's taste to give it: `departure` scales
// everything that makes them differ (noise, the weight of their own taste, their biases),
// 1 being the members' default profile.
struct Level {
  std::string name;
  double icc = 0.5;
  double departure = 1.0;
  double calibrated_icc = 0.0;  ///< what the calibration reached
};

odori::bots::EvaluatorProfile MemberProfile(double departure) {
  const odori::bots::EvaluatorProfile standard;
  odori::bots::EvaluatorProfile p = standard;
  p.noise = standard.noise * departure;
  p.agreement = std::max(0.0, 1.0 - (1.0 - standard.agreement) * departure);
  return p;
}

double BiasSpread(double departure) { return odori::bots::BotOptions{}.bias_spread * departure; }

double TrueScore(const Taste& taste, const std::vector<std::int64_t>& elements) {
  return 0.5 * (taste.True(0, elements) + taste.True(1, elements));
}

std::string Fixed(double x, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, x);
  return text;
}

// What one session showed.
struct Run {
  std::vector<int> ratings;  ///< human ratings in each generation
  std::vector<double> best;  ///< best true score among each generation's candidates
  std::vector<std::optional<double>> rmse;  ///< the machine's, on held-out candidates
  std::vector<std::optional<double>> agreement;  ///< the machine's with the panel, pooled
  std::vector<std::optional<double>> typical_rater;  ///< a typical member's with the rest
  std::vector<double> confidence;           ///< the trust rule's, by generation (0 while undecided)
  std::optional<int> to_target;             ///< human ratings until the target was reached
  int trusted = 0;  ///< generations in which the machine scored candidates alone
  std::vector<bool> trusted_in;          ///< by generation
  std::vector<bool> varied_in;           ///< bred more varied (see docs/EVOLUTION.md)
  std::optional<int> target_generation;  ///< the generation in which the target was reached
  std::vector<double> first_icc;         ///< the panel's ICC(2,1) in generation 0, by criterion
  int total = 0;     ///< human ratings in all the generations it ran
  double final_best = 0.0;  ///< the best true score found in the first `generations`
  /// The panel's own agreement (Krippendorff's alpha, interval) in each generation, by criterion.
  std::map<std::string, std::vector<double>> panel_alpha;
};

// Whether a session's best true score in the first generations is at least the plain one's.
bool NoWorse(const Run& run, const Run& plain) { return run.final_best >= plain.final_best - 1e-9; }

// The best true score any candidate can have: on each evolving limb the element the two
// criteria like best together, the other limbs as the base posture has them.
double BestPossible(const Taste& taste, std::vector<std::int64_t> elements,
                    const std::vector<std::size_t>& evolving, const ElementCoordinates& at) {
  for (std::size_t l : evolving) {
    double top = -1.0;
    for (std::int64_t id : at.limbs[l])
      if (const double v = taste.Liking(0, l, id) + taste.Liking(1, l, id); v > top) {
        top = v;
        elements[l] = id;
      }
  }
  return TrueScore(taste, elements);
}

// Runs one session for `s.generations` and on, until it has reached `target`, for at most
// `s.longest` generations: the operator closes it then, as it watches the events live.
std::optional<Run> RunSession(const std::string& url, const std::string& space,
                              const std::vector<std::string>& limbs, const Settings& s,
                              std::uint64_t seed, bool machine, const Taste& taste, double target,
                              const std::shared_ptr<const ElementCoordinates>& coordinates,
                              double departure) {
  odori::client::ProtocolClient::Options o;
  o.url = url;
  o.token = kOperatorToken;
  o.client_name = "human_load_bench";
  auto op = odori::client::ProtocolClient::Connect(o);
  if (!op.ok()) {
    std::fprintf(stderr, "human_load_bench: %s\n", op.error().ToString().c_str());
    return std::nullopt;
  }
  const int longest = std::max(s.generations, s.longest);  // the session ends itself there
  json create{{"space", space},         {"limbs", limbs}, {"population", s.population},
              {"generations", longest}, {"seed", seed}, {"panel", s.panel}};
  if (machine)
    create["machine"] = {{"min_share", s.min_share},
                         {"pool", s.pool},
                         {"ahead", s.ahead},
                         {"indistinct", s.indistinct},
                         {"trust_items", s.trust_items},
                         {"elite", s.elite},
                         {"screen", s.screen},
                         {"trust_on", s.trust_on},
                         {"vary_first", s.vary_first},
                         {"full_when_trusted", s.full_when_trusted}};
  auto created = (*op)->Request("session.create", create);
  if (!created.ok()) {
    std::fprintf(stderr, "human_load_bench: %s\n", created.error().ToString().c_str());
    return std::nullopt;
  }
  const std::string session = (*created)["session"].get<std::string>();
  if (auto started = (*op)->Request("session.control", {{"session", session}, {"action", "start"}});
      !started.ok()) {
    std::fprintf(stderr, "human_load_bench: %s\n", started.error().ToString().c_str());
    return std::nullopt;
  }
  odori::bots::BotOptions b;
  b.url = url;
  b.session = session;
  b.operator_token = kOperatorToken;
  b.count = s.panel;
  b.seed = seed;
  b.coordinates = coordinates;
  b.profile = MemberProfile(departure);
  b.bias_spread = BiasSpread(departure);
  std::optional<odori::Result<std::vector<odori::bots::BotReport>>> reports;
  std::thread panel([&] { reports = odori::bots::RunBots(b); });
  // Everything that happens, from the session's events as they come (its creator receives
  // them from the start; resuming from 0 makes sure of it, and what comes twice is skipped).
  Run run;
  std::int64_t seen = 0;
  int cumulative = 0;
  double best_so_far = 0.0;
  std::size_t completed = 0;
  bool watching = (*op)->Follow(session, 0).ok(), closing = false;
  while (watching) {
    auto event = (*op)->NextEvent(std::chrono::seconds(60));
    watching = event.ok();
    if (!watching) break;
    const std::int64_t seq = (*event)["seq"].get<std::int64_t>();
    if (seq <= seen) continue;
    seen = seq;
    const std::string name = (*event)["name"].get<std::string>();
    const json& data = (*event)["data"];
    if (name == "generation.started") {
      double best = 0.0;
      for (const json& c : data["candidates"])
        best = std::max(best, TrueScore(taste, c["elements"].get<std::vector<std::int64_t>>()));
      run.best.push_back(best);
      const bool trusted = data.contains("machine") && data["machine"].value("trusted", false);
      run.trusted += trusted ? 1 : 0;
      run.trusted_in.push_back(trusted);
      run.varied_in.push_back(data.contains("machine") && data["machine"].value("varied", false));
      run.ratings.push_back(0);
      run.rmse.emplace_back();
      run.agreement.emplace_back();
      run.typical_rater.emplace_back();
      run.confidence.push_back(0.0);
    } else if (name == "score.accepted") {
      ++run.ratings.back();
    } else if (name == "generation.completed") {
      ++completed;
      cumulative += run.ratings.back();
      best_so_far = std::max(best_so_far, run.best.back());
      if (!run.to_target && best_so_far >= target) {
        run.to_target = cumulative;
        run.target_generation = static_cast<int>(completed) - 1;
      }
      const int ran = static_cast<int>(completed);
      if (ran <= s.generations) run.final_best = best_so_far;
      if (run.to_target && ran >= s.generations && ran < longest && !closing) {
        closing = true;
        if (!(*op)->Request("session.control", {{"session", session}, {"action", "close"}}).ok())
          watching = false;
      }
      if (data.contains("machine") && data["machine"]["rmse"].is_number())
        run.rmse.back() = data["machine"]["rmse"].get<double>();
      if (data.contains("machine") && data["machine"]["agreement"].is_number())
        run.agreement.back() = data["machine"]["agreement"].get<double>();
      if (data.contains("machine") && data["machine"].value("typical_rater", json()).is_number())
        run.typical_rater.back() = data["machine"]["typical_rater"].get<double>();
      if (data.contains("machine") && data["machine"].value("confidence", json()).is_number())
        run.confidence.back() = data["machine"]["confidence"].get<double>();
    } else if (name == "session.finished" || name == "session.closed") {
      break;
    }
  }
  panel.join();
  if (!watching) {
    std::fprintf(stderr, "human_load_bench: lost the events of session %s\n", session.c_str());
    return std::nullopt;
  }
  if (!reports->ok()) {
    std::fprintf(stderr, "human_load_bench: %s\n", reports->error().ToString().c_str());
    return std::nullopt;
  }
  for (const auto& r : **reports)
    if (!r.error.empty()) {
      std::fprintf(stderr, "human_load_bench: %s stopped: %s\n", r.name.c_str(), r.error.c_str());
      return std::nullopt;
    }
  // A generation the close cut short counts for nothing.
  run.ratings.resize(completed);
  run.best.resize(completed);
  run.rmse.resize(completed);
  run.agreement.resize(completed);
  run.trusted_in.resize(completed);
  run.varied_in.resize(completed);
  run.typical_rater.resize(completed);
  run.confidence.resize(completed);
  run.total = cumulative;
  if (auto got = (*op)->Request("session.get", {{"session", session}}); got.ok())
    for (const json& g : (*got)["agreement"]) {
      for (const auto& [criterion, alpha] : g["alpha"].items())
        if (alpha.is_number()) run.panel_alpha[criterion].push_back(alpha.get<double>());
      if (g["generation"] == 0 && g.contains("statistics"))
        for (const auto& [criterion, st] : g["statistics"].items())
          if (st.value("icc_single", json()).is_number())
            run.first_icc.push_back(st["icc_single"].get<double>());
    }
  (*op)->Close();
  return run;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return 0.0;
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The simulated panel's ICC(2,1), the mean over the two criteria and five panel seeds, on
// kCalibrationPostures varied postures (each evolving limb a random element of the space, the
// others the base's), rated by fresh members (no fatigue) departing by `departure`.
constexpr int kCalibrationPostures = 60;

double PanelIcc(double departure, const std::vector<std::int64_t>& base,
                const std::vector<std::size_t>& evolving,
                const std::shared_ptr<const ElementCoordinates>& at) {
  double sum = 0.0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    odori::bots::EvaluatorProfile profile = MemberProfile(departure);
    profile.fatigue = 0.0;
    auto panel = odori::bots::SimulatedPanel(3, seed, profile, BiasSpread(departure), at);
    std::mt19937_64 random(seed * 7919);
    std::vector<std::vector<std::int64_t>> postures;
    for (int i = 0; i < kCalibrationPostures; ++i) {
      std::vector<std::int64_t> e = base;
      for (std::size_t l : evolving) e[l] = at->limbs[l][random() % at->limbs[l].size()];
      postures.push_back(std::move(e));
    }
    for (std::size_t c = 0; c < 2; ++c) {
      std::vector<std::vector<double>> table;
      for (const auto& p : postures) {
        std::vector<double> row;
        for (auto& member : panel) row.push_back(member.Score(c, 1, 10, p));
        table.push_back(std::move(row));
      }
      if (auto icc = odori::session::IntraclassCorrelation(table)) {
        sum += icc->single;
        ++n;
      }
    }
  }
  return n > 0 ? sum / n : 0.0;
}

// The departure that gives the panel an ICC(2,1) of `icc` (bisection: members that depart
// more agree less).
Level Calibrate(const std::string& name, double icc, const std::vector<std::int64_t>& base,
                const std::vector<std::size_t>& evolving,
                const std::shared_ptr<const ElementCoordinates>& at) {
  Level level{name, icc, 0.0, 0.0};
  double low = 0.0, high = 5.0;
  for (int i = 0; i < 20; ++i) {
    const double mid = 0.5 * (low + high);
    (PanelIcc(mid, base, evolving, at) > icc ? low : high) = mid;
  }
  level.departure = 0.5 * (low + high);
  level.calibrated_icc = PanelIcc(level.departure, base, evolving, at);
  return level;
}

int Bench(const Settings& s) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() /
                       ("odori-human-load-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string db = (dir / "odori.sqlite").string();
  if (std::system((std::string(ODORI_BENCH_ODORI) + " space demo --db " + db + " >/dev/null")
                      .c_str()) != 0) {
    std::fprintf(stderr, "human_load_bench: odori space demo failed\n");
    return 1;
  }
  auto store = odori::space::OpenSqliteStore(fs::path(db));
  if (!store.ok()) {
    std::fprintf(stderr, "human_load_bench: %s\n", store.error().ToString().c_str());
    return 1;
  }
  auto names = (*store)->ListSpaces();
  if (!names.ok() || names->empty()) return 1;
  auto space = (*store)->LoadSpace(names->front());
  if (!space.ok()) return 1;
  const odori::space::DanceSpace& ds = *space;
  std::vector<std::string> limbs;
  std::vector<std::size_t> evolving;
  for (std::size_t l = 0; l < ds.limbs().size(); ++l)
    if (ds.limbs()[l].constraint == odori::space::Constraint::kFree &&
        ds.elements(static_cast<int>(l)).size() > 1) {
      limbs.push_back(ds.limbs()[l].name);
      evolving.push_back(l);
    }
  const odori::space::Posture* base = nullptr;
  for (const odori::space::Posture& p : ds.postures())
    if (p.demonstration != 0 && !base) base = &p;
  if (!base) base = &ds.postures().front();
  const auto coordinates = CoordinatesOf(ds);

  const odori::bench::Child server = odori::bench::Spawn(
      {ODORI_BENCH_ODORI, "serve", "--db", db, "--port", "0", "--render-workers", "0",
       "--operator-token", kOperatorToken},
      "odori: serving on http://127.0.0.1:");
  const std::string url = "ws://127.0.0.1:" + std::to_string(server.port) + "/ws";

  std::vector<Level> levels;
  for (const auto& [name, icc] :
       std::vector<std::pair<std::string, double>>{{"low", 0.3}, {"medium", 0.5}, {"high", 0.7}})
    if (s.reliability == "all" || s.reliability == name)
      levels.push_back(Calibrate(name, icc, base->elements, evolving, coordinates));
  std::vector<std::string> summary;
  for (const Level& level : levels) {
    std::printf(
        "\n%s reliability: the simulated panel's ICC(2,1) on %d varied postures %.2f "
        "(target %.2f): members departing %.2fx as far as the default ones (noise %.2f "
        "points growing with fatigue, %.0f%% own taste, biases within +-%.1f points)\n",
        level.name.c_str(), kCalibrationPostures, level.calibrated_icc, level.icc, level.departure,
        9 * MemberProfile(level.departure).noise,
        100 * (1 - MemberProfile(level.departure).agreement), 9 * BiasSpread(level.departure));
    std::printf(
        "human load: %d seeds, population %d, %d generations (on to at most %d until the "
        "target is reached), %d simulated evaluators over the protocol; semi-interactive: "
        "the machine trusted once it agrees with the panel as a typical member does, "
        "people then auditing %.0f%%, each generation chosen from %dx as many, bred %d "
        "generations ahead; indistinct %s%s%s, trust judged on %d candidates and on %s, elite "
        "%s, far children screened %dx\n",
        s.seeds, s.population, s.generations, std::max(s.generations, s.longest), s.panel,
        100 * s.min_share, s.pool, s.ahead, s.indistinct.c_str(),
        s.vary_first ? ", varied too until the panel is measured on bred candidates" : "",
        s.full_when_trusted ? ", varied in full when trusted" : "", s.trust_items,
        s.trust_on.c_str(), s.elite.c_str(), s.screen);
    std::printf(
        "(the \"end\" columns: the best true score found in the first %d generations; "
        "\"semi @budget\": within the ratings plain used in them)\n",
        s.generations);
    std::printf("%4s %8s %8s %8s | %14s %14s | %9s %9s %9s\n", "seed", "base", "possible", "target",
                "plain ratings", "semi ratings", "plain end", "semi  ", "semi end");
    std::printf("%4s %8s %8s %8s | %14s %14s | %9s %9s %9s\n", "", "", "", "", "", "", "",
                "@budget", "");
    std::vector<double> plain_needed, semi_needed, plain_end, semi_end, semi_at_budget;
    std::vector<std::vector<double>> ablation_ratios(std::size(kAblations));
    int plain_missed = 0, semi_missed = 0, trusted = 0, semi_generations = 0;
    std::vector<bool> plain_reached, semi_reached;
    int plain_within = 0, semi_within = 0, after_third = 0, trusted_after_third = 0;
    int varied_after_third = 0, semi_no_worse = 0;
    std::string semi_worse;  // the seeds where semi ended below plain, with both scores
    std::vector<int> ablation_no_worse(std::size(kAblations), 0);
    std::vector<double> first_icc;
    std::map<int, std::vector<double>> rmse_by_generation, agreement_by_generation,
        typical_by_generation;
    std::map<std::string, std::vector<double>> panel_alpha;  // plain sessions: humans score all
    const auto t0 = std::chrono::steady_clock::now();
    // The seeds' sessions, `jobs` seeds at a time (each session waits on its panel and on the
    // server far more than it computes); reported below in seed order.
    struct SeedRuns {
      double from = 0.0, possible = 0.0, target = 0.0;
      std::optional<Run> plain, semi;
      std::vector<std::optional<Run>> ablated =
          std::vector<std::optional<Run>>(std::size(kAblations));
      bool failed = false;
    };
    std::vector<SeedRuns> seeds(static_cast<std::size_t>(s.seeds));
    std::atomic<int> next_seed{0};
    std::atomic<bool> any_failed{false};  // then no worker takes another seed
    auto run_seeds = [&] {
      for (int i; !any_failed && (i = next_seed++) < s.seeds;) {
        SeedRuns& r = seeds[static_cast<std::size_t>(i)];
        const auto seed = static_cast<std::uint64_t>(s.first_seed + i);
        const Taste taste = odori::bots::PanelTaste(seed, coordinates);
        r.from = TrueScore(taste, base->elements);
        r.possible = BestPossible(taste, base->elements, evolving, *coordinates);
        r.target = r.from + s.progress * (r.possible - r.from);
        r.plain = RunSession(url, ds.name(), limbs, s, seed, false, taste, r.target, coordinates,
                             level.departure);
        r.semi = RunSession(url, ds.name(), limbs, s, seed, true, taste, r.target, coordinates,
                            level.departure);
        r.failed = !r.plain || !r.semi;
        for (std::size_t a = 0; a < std::size(kAblations) && !r.failed; ++a) {
          if (!Ablated(s, a)) continue;
          Settings without = s;
          kAblations[a].apply(&without);
          r.ablated[a] = RunSession(url, ds.name(), limbs, without, seed, true, taste, r.target,
                                    coordinates, level.departure);
          r.failed = !r.ablated[a];
        }
        if (r.failed) any_failed = true;
      }
    };
    std::vector<std::thread> workers;
    for (int j = 0; j < std::clamp(s.jobs, 1, s.seeds); ++j) workers.emplace_back(run_seeds);
    for (std::thread& w : workers) w.join();
    for (const SeedRuns& r : seeds)
      if (r.failed) {
        odori::bench::Stop(server);
        return 1;
      }
    for (int k = s.first_seed; k < s.first_seed + s.seeds; ++k) {
      const SeedRuns& ran = seeds[static_cast<std::size_t>(k - s.first_seed)];
      const double from = ran.from, possible = ran.possible, target = ran.target;
      const std::optional<Run>& plain = ran.plain;
      const std::optional<Run>& semi = ran.semi;
      for (std::size_t a = 0; a < std::size(kAblations); ++a) {
        if (!Ablated(s, a)) continue;
        const std::optional<Run>& run = ran.ablated[a];
        const double plain_count = plain->to_target ? *plain->to_target : plain->total;
        const double count = run->to_target ? *run->to_target : run->total;
        ablation_ratios[a].push_back(plain_count / std::max(count, 1.0));
        ablation_no_worse[a] += NoWorse(*run, *plain) ? 1 : 0;
      }
      auto cell = [](const Run& r) {
        return r.to_target ? std::to_string(*r.to_target) : "> " + std::to_string(r.total);
      };
      // The best the semi-interactive session had found within the plain session's budget (of
      // its first generations).
      const auto plain_first =
          std::min(plain->ratings.size(), static_cast<std::size_t>(s.generations));
      const auto first_of_plain = plain->ratings.begin() + static_cast<std::ptrdiff_t>(plain_first);
      const auto budget =
          static_cast<std::size_t>(std::accumulate(plain->ratings.begin(), first_of_plain, 0));
      double at_budget = 0.0;
      for (std::size_t g = 0, cumulative = 0; g < semi->best.size(); ++g) {
        cumulative += static_cast<std::size_t>(semi->ratings[g]);
        if (cumulative > budget) break;
        at_budget = std::max(at_budget, semi->best[g]);
      }
      semi_at_budget.push_back(at_budget);
      std::printf("%4d %8.3f %8.3f %8.3f | %14s %14s | %9.3f %9.3f %9.3f\n", k, from, possible,
                  target, cell(*plain).c_str(), cell(*semi).c_str(), plain->final_best, at_budget,
                  semi->final_best);
      std::fflush(stdout);
      if (std::getenv("ODORI_BENCH_TRACE")) {
        for (const auto& [criterion, v] : plain->panel_alpha) {
          std::fprintf(stderr, "  plain alpha %s:", criterion.c_str());
          for (double a : v) std::fprintf(stderr, " %.2f", a);
          std::fprintf(stderr, "\n");
        }
        for (std::size_t g = 0; g < semi->best.size(); ++g)
          std::fprintf(stderr,
                       "  semi g%zu: %d ratings, best %.3f%s%s, machine %+.2f, typical %+.2f, "
                       "confidence %.2f\n",
                       g, semi->ratings[g], semi->best[g], semi->trusted_in[g] ? ", trusted" : "",
                       semi->varied_in[g] ? ", varied" : "", semi->agreement[g].value_or(NAN),
                       semi->typical_rater[g].value_or(NAN), semi->confidence[g]);
      }
      // A seed that does not reach the target counts with every rating it used (a lower bound).
      plain_needed.push_back(plain->to_target ? *plain->to_target : plain->total);
      semi_needed.push_back(semi->to_target ? *semi->to_target : semi->total);
      plain_missed += !plain->to_target;
      semi_missed += !semi->to_target;
      plain_reached.push_back(plain->to_target.has_value());
      semi_reached.push_back(semi->to_target.has_value());
      plain_within += plain->target_generation && *plain->target_generation < s.generations;
      semi_within += semi->target_generation && *semi->target_generation < s.generations;
      for (std::size_t g = 3; g < semi->trusted_in.size(); ++g) {
        ++after_third;
        trusted_after_third += semi->trusted_in[g] ? 1 : 0;
        varied_after_third += semi->varied_in[g] ? 1 : 0;
      }
      if (NoWorse(*semi, *plain))
        ++semi_no_worse;
      else
        semi_worse += (semi_worse.empty() ? "" : ", ") + std::to_string(k) + " (" +
                      Fixed(semi->final_best, 4) + " against " + Fixed(plain->final_best, 4) + ")";
      first_icc.insert(first_icc.end(), plain->first_icc.begin(), plain->first_icc.end());
      trusted += semi->trusted;
      semi_generations += static_cast<int>(semi->best.size());
      plain_end.push_back(plain->final_best);
      for (const auto& [criterion, v] : plain->panel_alpha)
        panel_alpha[criterion].insert(panel_alpha[criterion].end(), v.begin(), v.end());
      semi_end.push_back(semi->final_best);
      // By generation over the first ones, which every seed ran.
      const auto first = std::min(semi->rmse.size(), static_cast<std::size_t>(s.generations));
      for (std::size_t g = 0; g < first; ++g)
        if (semi->rmse[g]) rmse_by_generation[static_cast<int>(g)].push_back(*semi->rmse[g]);
      for (std::size_t g = 0; g < first; ++g)
        if (semi->agreement[g])
          agreement_by_generation[static_cast<int>(g)].push_back(*semi->agreement[g]);
      for (std::size_t g = 0; g < first; ++g)
        if (semi->typical_rater[g])
          typical_by_generation[static_cast<int>(g)].push_back(*semi->typical_rater[g]);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    std::printf(
        "the simulated panel's own agreement (Krippendorff's alpha, interval, per "
        "generation of the plain sessions, median):");
    for (const auto& [criterion, v] : panel_alpha)
      std::printf(" %s %.2f", criterion.c_str(), Median(v));
    std::printf("\n");
    std::printf(
        "machine evaluator RMSE against the panel's trimmed mean (held-out candidates), "
        "by generation, median over seeds:\n ");
    for (const auto& [g, v] : rmse_by_generation) std::printf(" g%d %.2f", g, Median(v));
    std::printf(
        "\nits agreement with the panel (alpha, the lower criterion, over the last "
        "generations' held-out candidates), median over seeds:\n ");
    for (const auto& [g, v] : agreement_by_generation) std::printf(" g%d %.2f", g, Median(v));
    std::printf(
        "\na typical panel member's with the others (the same candidates), median over "
        "seeds:\n ");
    for (const auto& [g, v] : typical_by_generation) std::printf(" g%d %.2f", g, Median(v));
    std::printf("\n");
    const double plain_median = Median(plain_needed), semi_median = Median(semi_needed);
    std::printf(
        "BM_HumanRatingsToTarget/plain  median %.0f ratings (%d of %d seeds missed the "
        "target)\n",
        plain_median, plain_missed, s.seeds);
    std::printf(
        "BM_HumanRatingsToTarget/semi   median %.0f ratings (%d of %d seeds missed the "
        "target)\n",
        semi_median, semi_missed, s.seeds);
    // A seed that missed counts with every rating it used: when half the plain seeds missed, the
    // plain median, and so the ratio, is a lower bound.
    const bool at_least = 2 * plain_missed >= s.seeds && 2 * semi_missed < s.seeds;
    std::printf("BM_HumanRatingsRatio           %s%.1fx fewer   target >= 8x\n",
                at_least ? "at least " : "", semi_median > 0 ? plain_median / semi_median : 0.0);
    // The ratio of medians, seed by seed: where each mode needed fewer.
    int fewer = 0, same = 0, more = 0;
    for (std::size_t k = 0; k < semi_needed.size(); ++k)
      (semi_needed[k] < plain_needed[k]    ? fewer
       : semi_needed[k] == plain_needed[k] ? same
                                           : more)++;
    std::printf(
        "seed by seed: the semi-interactive mode needed fewer ratings on %d, as many on %d, "
        "more on %d\n",
        fewer, same, more);
    std::printf(
        "machine evaluator trusted to score alone in %d of %d semi-interactive "
        "generations\n",
        trusted, semi_generations);
    std::printf(
        "BM_FinalBestTrueScore          plain %.3f  semi %.3f (medians; semi within the "
        "plain budget %.3f)\n",
        Median(plain_end), Median(semi_end), Median(semi_at_budget));
    std::printf("(%.1f s for %d sessions)\n", seconds, 2 * s.seeds);

    // Censored counts: a seed that missed the target enters with every rating it used.
    std::vector<odori::bench::Censored> plain_counts, semi_counts;
    std::vector<double> ratios;
    for (std::size_t k = 0; k < plain_needed.size(); ++k) {
      plain_counts.push_back({plain_needed[k], plain_reached[k]});
      semi_counts.push_back({semi_needed[k], semi_reached[k]});
      ratios.push_back(plain_needed[k] / std::max(semi_needed[k], 1.0));
    }
    const auto interval = odori::bench::GeometricMeanRatio(ratios);
    auto km = [](const std::vector<odori::bench::Censored>& c) {
      const auto m = odori::bench::KaplanMeierMedian(c);
      char text[64];
      if (m)
        std::snprintf(text, sizeof text, "%.0f", *m);
      else
        std::snprintf(text, sizeof text, "not reached (> half censored)");
      return std::string(text);
    };
    std::printf(
        "paired ratio plain/semi per seed: geometric mean %.1fx (95%% bootstrap CI "
        "%.1f-%.1f; a seed plain missed enters as a lower bound, one semi missed as an "
        "upper)\n",
        interval.geometric_mean, interval.low, interval.high);
    std::printf("Kaplan-Meier median ratings to target: plain %s, semi %s\n",
                km(plain_counts).c_str(), km(semi_counts).c_str());
    std::printf("reached the target within %d generations: plain %d of %d seeds, semi %d of %d\n",
                s.generations, plain_within, s.seeds, semi_within, s.seeds);
    const double trusted_share = after_third > 0 ? 100.0 * trusted_after_third / after_third : 0.0;
    std::printf(
        "machine trusted in %.0f%% of the semi-interactive generations after the third "
        "(%d of %d)\n",
        trusted_share, trusted_after_third, after_third);
    std::printf(
        "varied (after an indistinct panel, or before the panel was measured on bred "
        "candidates): %d of those %d generations\n",
        varied_after_third, after_third);
    std::printf(
        "semi no worse than plain (best true score in the first %d generations) on %d of %d "
        "seeds%s%s\n",
        s.generations, semi_no_worse, s.seeds, semi_worse.empty() ? "" : "; worse on ",
        semi_worse.c_str());
    std::printf("the panel's ICC(2,1) in the sessions' first (varied) generation, median: %.2f\n",
                Median(first_icc));
    char line[256];
    std::snprintf(
        line, sizeof line,
        "human load (%s reliability, %d seeds): %.1f x fewer ratings (95%% CI %.1f-%.1f), "
        "machine trusted in %.0f%% of generations after the third",
        level.name.c_str(), s.seeds, interval.geometric_mean, interval.low, interval.high,
        trusted_share);
    summary.push_back(line);
    for (std::size_t a = 0; a < std::size(kAblations); ++a) {
      if (!Ablated(s, a)) continue;
      const auto without = odori::bench::GeometricMeanRatio(ablation_ratios[a]);
      std::printf(
          "  %s: %.1fx fewer ratings than plain (95%% CI %.1f-%.1f), no worse than plain on %d of "
          "%d seeds\n",
          kAblations[a].name, without.geometric_mean, without.low, without.high,
          ablation_no_worse[a], s.seeds);
    }
  }
  odori::bench::Stop(server);
  fs::remove_all(dir);
  std::printf("\n");
  // The medium level's line last.
  std::stable_sort(summary.begin(), summary.end(), [](const std::string& a, const std::string& b) {
    return (a.find("(medium") == std::string::npos) > (b.find("(medium") == std::string::npos);
  });
  for (const std::string& line : summary) std::printf("%s\n", line.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const char* v = argv[i + 1];
    if (flag == "--seeds") s.seeds = std::atoi(v);
    else if (flag == "--population") s.population = std::atoi(v);
    else if (flag == "--generations") s.generations = std::atoi(v);
    else if (flag == "--longest") s.longest = std::atoi(v);
    else if (flag == "--panel") s.panel = std::atoi(v);
    else if (flag == "--min-share") s.min_share = std::atof(v);
    else if (flag == "--pool") s.pool = std::atoi(v);
    else if (flag == "--ahead") s.ahead = std::atoi(v);
    else if (flag == "--progress") s.progress = std::atof(v);
    else if (flag == "--first-seed")
      s.first_seed = std::atoi(v);
    else if (flag == "--indistinct")
      s.indistinct = v;
    else if (flag == "--trust-items")
      s.trust_items = std::atoi(v);
    else if (flag == "--elite")
      s.elite = v;
    else if (flag == "--screen")
      s.screen = std::atoi(v);
    else if (flag == "--trust-on")
      s.trust_on = v;
    else if (flag == "--jobs")
      s.jobs = std::atoi(v);
    else if (flag == "--vary-first")
      s.vary_first = std::string(v) == "on";
    else if (flag == "--full-when-trusted")
      s.full_when_trusted = std::string(v) == "on";
    else if (flag == "--reliability")
      s.reliability = v;
    else if (flag == "--ablations") {
      if (!AblationsOf(v, &s.ablations)) {
        std::fprintf(stderr,
                     "human_load_bench: --ablations is on, off or a list of numbers from 1 to "
                     "%zu, as 2,4\n",
                     std::size(kAblations));
        return 2;
      }
    } else {
      std::fprintf(stderr, "human_load_bench: unknown option %s\n", flag.c_str());
      return 2;
    }
  }
  if (s.reliability != "low" && s.reliability != "medium" && s.reliability != "high" &&
      s.reliability != "all") {
    std::fprintf(stderr, "human_load_bench: --reliability is low, medium, high or all\n");
    return 2;
  }
  return Bench(s);
}
