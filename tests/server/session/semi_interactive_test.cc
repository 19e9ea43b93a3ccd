// Semi-interactive evolution in the session engine: a machine evaluator that agrees with the
// panel takes over most of each generation, one that does not never scores alone.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "server/session/session_command.h"
#include "server/session/session_engine.h"
#include "tests/server/session/engine_testing.h"

namespace odori::session {
namespace {

using nlohmann::json;
using namespace testing;  // NOLINT(google-build-using-namespace)

// What every evaluator of the test panel gives a genome on a criterion: all agree.
int Truth(const Genome& g, std::size_t criterion) {
  std::uint64_t h = 0x9e3779b97f4a7c15ull + criterion;
  for (space::ElementId e : g) h = (h ^ static_cast<std::uint64_t>(e)) * 0x100000001b3ull;
  return 1 + static_cast<int>((h >> 17) % 10);
}

// Each member rates the panel's truth with a disagreement of its own (up to 2 points either
// way), so that a typical member agrees with the others well but not perfectly.
int MemberRating(const char* member, const Genome& g, std::size_t criterion) {
  std::uint64_t h = 0xcbf29ce484222325ull + criterion;
  for (const char* c = member; *c; ++c) h = (h ^ static_cast<std::uint64_t>(*c)) * 0x100000001b3ull;
  for (space::ElementId e : g) h = (h ^ static_cast<std::uint64_t>(e)) * 0x100000001b3ull;
  const int off = static_cast<int>((h >> 23) % 5) - 2;
  return std::clamp(Truth(g, criterion) + off, 1, 10);
}

// How a member of the test panel rates a genome on a criterion.
using Rating = int (*)(const char* member, const Genome& g, std::size_t criterion);
int TruthRating(const char*, const Genome& g, std::size_t criterion) { return Truth(g, criterion); }

// A machine evaluator that knows the panel's mind once it has learned anything (or, with
// `contrary`, says the opposite).
class ScriptedScorer final : public MachineScorer {
 public:
  /// `exact_panel`: the panel gives the truth, so that the lessons must be it.
  explicit ScriptedScorer(bool contrary, bool exact_panel = true)
      : contrary_(contrary), exact_panel_(exact_panel) {}
  struct CountedLesson final : Lesson {
    void Run() override { ++runs; }
    std::size_t samples = 0;
    int runs = 0;
  };
  std::unique_ptr<Lesson> Prepare(const std::vector<Genome>& genomes,
                                  const std::vector<std::vector<double>>& targets) override {
    EXPECT_EQ(genomes.size(), targets.size());
    for (std::size_t i = 0; i < genomes.size() && exact_panel_; ++i)
      for (std::size_t c = 0; c < targets[i].size(); ++c)
        EXPECT_EQ(targets[i][c], Truth(genomes[i], c)) << "it learns the panel's final scores";
    auto lesson = std::make_unique<CountedLesson>();
    lesson->samples = genomes.size();
    return lesson;
  }
  void Adopt(Lesson& lesson) override {
    auto& counted = dynamic_cast<CountedLesson&>(lesson);
    EXPECT_EQ(counted.runs, 1) << "a lesson is run once before it is adopted";
    samples = counted.samples;
    ++learned;
  }
  std::size_t samples = 0;
  [[nodiscard]] std::optional<MachineEstimate> Estimate(const Genome& g) const override {
    if (learned == 0) return std::nullopt;
    MachineEstimate e;
    for (std::size_t c = 0; c < 2; ++c) {
      const double t = Truth(g, c);
      e.mean.push_back(contrary_ ? 11.0 - t : t);
      e.spread.push_back(0.1 * static_cast<double>(g.front() % 7));
    }
    return e;
  }
  int learned = 0;

 private:
  bool contrary_;
  bool exact_panel_;
};

SessionConfig MachineConfigured(std::uint64_t seed) {
  SessionConfig c = Config(seed);
  c.population = 10;
  c.generations = 4;
  c.machine.enabled = true;
  c.machine.threshold = 0.6;
  c.machine.min_share = 0.2;
  return c;
}

// Three evaluators score whatever they are given, as `rate` says (by default all give the
// panel's truth).
std::vector<std::uint64_t> Play(SessionEngine* engine, Rating rate = TruthRating) {
  std::vector<std::uint64_t> digests;
  for (const char* e : {"ana", "ben", "chie"}) Ok(engine->Join(e));
  Ok(engine->Start());
  int n = 0;
  while (engine->phase() == Phase::kRunning) {
    for (const char* e : {"ana", "ben", "chie"}) {
      const int generation = engine->generation();
      const std::vector<std::string> order = *engine->OrderOf(e);
      for (const std::string& cid : order) {
        const Genome& g = *engine->GenomeOf(cid);
        Ok(engine->Score(e,
                         ScoreFor(cid, "k" + std::to_string(n++), rate(e, g, 0), rate(e, g, 1))));
        digests.push_back(engine->Digest());
      }
      if (engine->generation() != generation) break;
    }
  }
  return digests;
}

// A session of these settings with the scripted machine, played to its end with `rate`; the
// digests of what each generation showed and scored in `digests`.
Result<SessionEngine> Played(const SessionConfig& c, Rating rate,
                             std::vector<std::uint64_t>* digests = nullptr) {
  auto engine =
      SessionEngine::Create("s1", Space(), c, {}, std::make_shared<ScriptedScorer>(false, false));
  if (engine.ok()) {
    auto played = Play(&*engine, rate);
    if (digests) *digests = std::move(played);
  }
  return engine;
}

// Two sessions of the same settings, played with the same ratings: what every generation
// showed and scored must be the same (replay). Returns the first, for its records.
Result<SessionEngine> PlayedTwiceAlike(const SessionConfig& c, Rating rate) {
  std::vector<std::uint64_t> first, second;
  auto a = Played(c, rate, &first);
  auto b = Played(c, rate, &second);
  if (!a.ok() || !b.ok()) return a.ok() ? b : a;
  EXPECT_EQ(second, first);
  return a;
}

TEST(SemiInteractiveTest, AMachineThatAgreesScoresMostCandidatesAlone) {
  auto scorer = std::make_shared<ScriptedScorer>(false);
  auto engine = SessionEngine::Create("s1", Space(), MachineConfigured(5), {}, scorer);
  ASSERT_TRUE(engine.ok()) << engine.error().ToString();
  for (const char* e : {"ana", "ben", "chie"}) Ok(engine->Join(e));
  Events started = Ok(engine->Start());
  ASSERT_EQ(engine->OrderOf("ana")->size(), 10u) << "nothing is learned yet: humans see all";

  // Generations 0 and 1 go to the humans: the machine learns from the first and is measured
  // on the second, which it had not seen.
  int n = 0;
  auto score_all = [&] {
    const int generation = engine->generation();
    for (const char* e : {"ana", "ben", "chie"}) {
      const std::vector<std::string> order = *engine->OrderOf(e);
      for (const std::string& cid : order) {
        const Genome& g = *engine->GenomeOf(cid);
        Ok(engine->Score(e, ScoreFor(cid, "k" + std::to_string(n++), Truth(g, 0), Truth(g, 1))));
      }
    }
    EXPECT_EQ(engine->generation(), generation + 1) << "the generation completed";
  };
  score_all();
  ASSERT_EQ(engine->machine_log().size(), 2u);
  EXPECT_FALSE(engine->machine_log()[0].agreement) << "nothing to compare in generation 0";
  EXPECT_FALSE(engine->machine_log()[1].trusted);
  EXPECT_EQ(engine->OrderOf("ana")->size(), 10u);
  score_all();
  const MachineGeneration& measured = engine->machine_log()[1];
  ASSERT_TRUE(measured.agreement);
  EXPECT_NEAR(*measured.agreement, 1.0, 1e-12);
  EXPECT_NEAR(*measured.rmse, 0.0, 1e-12);
  EXPECT_GE(measured.held_out, 3);

  // Generation 2: trusted; humans see the minimum share (two of ten), the machine the rest.
  const MachineGeneration& routed = engine->machine_log()[2];
  EXPECT_TRUE(routed.trusted);
  EXPECT_DOUBLE_EQ(routed.share, 0.2);
  EXPECT_EQ(routed.human, 2);
  EXPECT_EQ(routed.machine, 8);
  const std::vector<std::string> order = *engine->OrderOf("ana");
  ASSERT_EQ(order.size(), 2u);
  std::string by_machine;
  for (const auto& [cid, genome] : engine->candidates()) {
    if (engine->MachineScores(cid)) {
      EXPECT_EQ(std::count(order.begin(), order.end(), cid), 0);
      by_machine = cid;
    }
  }
  ASSERT_FALSE(by_machine.empty());
  EXPECT_EQ(Refused(engine->Score("ana", ScoreFor(by_machine, "x", 5, 5))).code,
            protocol::ErrorCode::kForbidden)
      << "a human cannot score what the machine scores";
  score_all();
  // The machine's candidates have results: its predictions, with no human count.
  const std::vector<CandidateResult>& g2 = engine->history()[2];
  ASSERT_EQ(g2.size(), 10u);
  int machine = 0;
  for (const CandidateResult& r : g2) {
    if (!r.machine) {
      EXPECT_EQ(r.criteria[0].count, 3);
      continue;
    }
    ++machine;
    EXPECT_EQ(r.criteria[0].count, 0);
    EXPECT_DOUBLE_EQ(r.criteria[0].final, Truth(r.genome, 0));
    EXPECT_DOUBLE_EQ(r.fitness, (Truth(r.genome, 0) + Truth(r.genome, 1)) / 2.0);
  }
  EXPECT_EQ(machine, 8);
  EXPECT_EQ(scorer->learned, 3);
  // The routing is in the events, for the journal and the operator.
  bool routed_event = false;
  for (const SessionEvent& e : started)
    if (e.name == "generation.started")
      routed_event = json::parse(e.data_json).at("machine").at("trusted") == false;
  EXPECT_TRUE(routed_event);
}

TEST(SemiInteractiveTest, AMachineThatDisagreesNeverScoresAlone) {
  auto engine = SessionEngine::Create("s1", Space(), MachineConfigured(5), {},
                                      std::make_shared<ScriptedScorer>(true));
  ASSERT_TRUE(engine.ok());
  Play(&*engine);
  EXPECT_EQ(engine->phase(), Phase::kFinished);
  ASSERT_EQ(engine->machine_log().size(), 4u);
  for (const MachineGeneration& m : engine->machine_log()) {
    EXPECT_FALSE(m.trusted);
    EXPECT_EQ(m.human, 10);
    if (m.agreement) {
      EXPECT_LT(*m.agreement, 0.0);
    }
  }
  for (const auto& generation : engine->history())
    for (const CandidateResult& r : generation) EXPECT_FALSE(r.machine);
}

TEST(SemiInteractiveTest, RoutingFollowsFromTheSeedAndTheCommands) {
  auto a = SessionEngine::Create("s1", Space(), MachineConfigured(9), {},
                                 std::make_shared<ScriptedScorer>(false));
  auto b = SessionEngine::Create("s1", Space(), MachineConfigured(9), {},
                                 std::make_shared<ScriptedScorer>(false));
  ASSERT_TRUE(a.ok() && b.ok());
  const auto digests = Play(&*a);
  EXPECT_EQ(Play(&*b), digests);
  EXPECT_TRUE(a->machine_log().back().trusted);
}

SessionConfig TrustedLikeARater(std::uint64_t seed) {
  SessionConfig c = MachineConfigured(seed);
  c.generations = 9;
  c.machine.trust_like_a_rater = true;
  return c;
}

TEST(SemiInteractiveTest, AMachineAsGoodAsATypicalMemberIsTrustedOnceEnoughIsPooled) {
  auto engine = SessionEngine::Create("s1", Space(), TrustedLikeARater(5), {},
                                      std::make_shared<ScriptedScorer>(false, false));
  ASSERT_TRUE(engine.ok()) << engine.error().ToString();
  Play(&*engine, MemberRating);
  const std::vector<MachineGeneration>& log = engine->machine_log();
  ASSERT_EQ(log.size(), 9u);
  // Generation 0 is learned from; later ones are measured on their candidates not learned
  // before, pooled. Until 20 are pooled nothing is decided; then the machine, which predicts
  // the panel's truth, agrees better than a member (who has a disagreement of its own) and is
  // trusted from the next generation on.
  int pooled = 0;
  std::size_t decided = 0;
  for (std::size_t g = 1; g < log.size() && !decided; ++g) {
    pooled += log[g].held_out;
    EXPECT_EQ(log[g].pooled, pooled) << "generation " << g;
    EXPECT_FALSE(log[g].trusted) << "generation " << g;
    if (pooled >= 20) decided = g;
  }
  ASSERT_GT(decided, 1u);
  ASSERT_LT(decided + 1, log.size());
  const MachineGeneration& judged = log[decided];
  ASSERT_TRUE(judged.agreement && judged.typical_rater);
  EXPECT_GT(*judged.agreement, *judged.typical_rater);
  EXPECT_GE(judged.confidence, 0.8);
  EXPECT_FALSE(judged.panel_indistinct);
  for (std::size_t g = decided + 1; g < log.size(); ++g) {
    EXPECT_TRUE(log[g].trusted) << "generation " << g;
    EXPECT_EQ(log[g].human, 2) << "people audit the minimum share";
    EXPECT_EQ(log[g].machine, 8);
  }
  int machine_results = 0;
  for (const CandidateResult& r : engine->history()[decided + 1])
    machine_results += r.machine ? 1 : 0;
  EXPECT_EQ(machine_results, 8);
}

TEST(SemiInteractiveTest, AMachineWorseThanATypicalMemberIsNeverTrustedLikeARater) {
  auto engine = SessionEngine::Create("s1", Space(), TrustedLikeARater(5), {},
                                      std::make_shared<ScriptedScorer>(true, false));
  ASSERT_TRUE(engine.ok());
  Play(&*engine, MemberRating);
  for (const MachineGeneration& m : engine->machine_log()) {
    EXPECT_FALSE(m.trusted);
    EXPECT_EQ(m.human, 10);
    EXPECT_LT(m.confidence, 0.5);
  }
}

TEST(SemiInteractiveTest, TrustLikeARaterIsJournaledAndReplaysTheSame) {
  ASSERT_TRUE(PlayedTwiceAlike(TrustedLikeARater(9), MemberRating).ok());
  const json config = json::parse(ConfigToJson(TrustedLikeARater(9)));
  EXPECT_EQ(config["machine"]["trust"], "like_a_rater");
  auto read = ConfigFromJson(config.dump());
  ASSERT_TRUE(read.ok());
  EXPECT_TRUE(read->machine.trust_like_a_rater);
  json old = config;
  old["machine"].erase("trust");  // a session journaled before the rule
  auto legacy = ConfigFromJson(old.dump());
  ASSERT_TRUE(legacy.ok());
  EXPECT_FALSE(legacy->machine.trust_like_a_rater);
}

// The three evaluators score all of the generation they are given, as the panel's truth says.
void ScoreTheGeneration(SessionEngine* engine) {
  for (const char* e : {"ana", "ben", "chie"}) {
    const std::vector<std::string> order = *engine->OrderOf(e);
    for (const std::string& cid : order) {
      const Genome& g = *engine->GenomeOf(cid);
      Ok(engine->Score(e, ScoreFor(cid, e + cid, Truth(g, 0), Truth(g, 1))));
    }
  }
}

// Every event of a session whose machine learns at once, and of the same session waiting at
// each generation's end for its machine to learn, given a lesson run elsewhere (or none, as
// replay does). Scores as the panel's truth says.
struct Learned {
  std::vector<std::pair<std::string, std::string>> events;  // name, data
  std::vector<std::uint64_t> digests;                       // after each generation
  int waits = 0;
};
Learned PlayLearning(bool wait, bool with_lesson) {
  SessionConfig c = MachineConfigured(11);
  c.machine.wait_for_learning = wait;
  auto scorer = std::make_shared<ScriptedScorer>(false);
  auto engine = SessionEngine::Create("s1", Space(), c, {}, scorer);
  EXPECT_TRUE(engine.ok());
  Learned out;
  auto keep = [&](const Events& events) {
    for (const SessionEvent& e : events) out.events.emplace_back(e.name, e.data_json);
  };
  for (const char* e : {"ana", "ben", "chie"}) keep(Ok(engine->Join(e)));
  keep(Ok(engine->Start()));
  int n = 0;
  while (engine->phase() == Phase::kRunning) {
    const int generation = engine->generation();
    for (const char* e : {"ana", "ben", "chie"}) {
      const std::vector<std::string> order = *engine->OrderOf(e);
      for (const std::string& cid : order) {
        const Genome& g = *engine->GenomeOf(cid);
        keep(Ok(engine->Score(e, ScoreFor(cid, "k" + std::to_string(n++), Truth(g, 0),
                                          Truth(g, 1)))));
      }
    }
    if (engine->learning()) {
      ++out.waits;
      EXPECT_EQ(engine->generation(), generation) << "nothing begins before the machine learned";
      std::shared_ptr<MachineScorer::Lesson> lesson;
      if (with_lesson) {
        lesson = engine->LessonToLearn();
        lesson->Run();
      }
      keep(Ok(engine->MachineLearned(generation, lesson)));
      EXPECT_FALSE(engine->learning());
    }
    out.digests.push_back(engine->Digest());
  }
  EXPECT_EQ(engine->phase(), Phase::kFinished);
  EXPECT_EQ(scorer->learned, c.generations);
  return out;
}

TEST(SemiInteractiveTest, WaitingForTheMachineToLearnChangesOnlyWhenTheNextGenerationBegins) {
  const Learned at_once = PlayLearning(false, false);
  const Learned apart = PlayLearning(true, true);
  const Learned replayed = PlayLearning(true, false);
  EXPECT_EQ(at_once.waits, 0);
  EXPECT_EQ(apart.waits, 4) << "every generation's end waits, the last one's too";
  EXPECT_EQ(replayed.waits, 4);
  EXPECT_EQ(apart.events, at_once.events) << "the same candidates, routing and results";
  EXPECT_EQ(apart.digests, at_once.digests);
  EXPECT_EQ(replayed.events, apart.events) << "learning on the spot is learning from the lesson";
  EXPECT_EQ(replayed.digests, apart.digests);
}

TEST(SemiInteractiveTest, WhileTheMachineLearnsNobodyIsGivenAnythingAndOnlyItsLessonIsTaken) {
  SessionConfig c = MachineConfigured(4);
  c.machine.wait_for_learning = true;
  auto scorer = std::make_shared<ScriptedScorer>(false);
  auto engine = SessionEngine::Create("s1", Space(), c, {}, scorer);
  ASSERT_TRUE(engine.ok());
  EXPECT_FALSE(engine->LessonToLearn()) << "nothing to learn before a generation ends";
  for (const char* e : {"ana", "ben", "chie"}) Ok(engine->Join(e));
  Ok(engine->Start());
  ScoreTheGeneration(&*engine);
  ASSERT_TRUE(engine->learning());
  const std::uint64_t waiting = engine->Digest();

  // An evaluator joining now waits for the next generation, like everyone else.
  const Events joined = Ok(engine->Join("dan"));
  ASSERT_EQ(joined.size(), 1u);
  EXPECT_EQ(joined[0].name, "panel.joined");
  EXPECT_FALSE(engine->OrderOf("dan"));
  EXPECT_EQ(Refused(engine->Score("ana", ScoreFor("g0c0", "again", 5, 5))).code,
            protocol::ErrorCode::kConflict);

  // Another generation's learning, or a session that does not wait, is refused.
  EXPECT_EQ(Refused(engine->MachineLearned(1, nullptr)).code, protocol::ErrorCode::kConflict);
  EXPECT_TRUE(engine->learning());
  auto lesson = std::shared_ptr<MachineScorer::Lesson>(engine->LessonToLearn());
  ASSERT_TRUE(lesson);
  EXPECT_EQ(scorer->learned, 0) << "preparing a lesson teaches nothing yet";
  lesson->Run();
  const Events next = Ok(engine->MachineLearned(0, lesson));
  EXPECT_NE(engine->Digest(), waiting);
  EXPECT_EQ(scorer->learned, 1);
  EXPECT_EQ(scorer->samples, 10u) << "every candidate of generation 0";
  ASSERT_FALSE(next.empty());
  EXPECT_EQ(next.front().name, "generation.started");
  EXPECT_EQ(engine->generation(), 1);
  ASSERT_TRUE(engine->OrderOf("dan")) << "the late evaluator is given the new generation";
  EXPECT_EQ(Refused(engine->MachineLearned(0, nullptr)).code, protocol::ErrorCode::kConflict)
      << "a generation learns once";

  SessionConfig at_once = MachineConfigured(4);
  auto plain = SessionEngine::Create("s2", Space(), at_once, {}, std::make_shared<ScriptedScorer>(false));
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(Refused(plain->MachineLearned(0, nullptr)).code, protocol::ErrorCode::kBadRequest);
}

TEST(SemiInteractiveTest, AClosedSessionLearnsNothingMore) {
  SessionConfig c = MachineConfigured(4);
  c.machine.wait_for_learning = true;
  auto engine = SessionEngine::Create("s1", Space(), c, {}, std::make_shared<ScriptedScorer>(false));
  ASSERT_TRUE(engine.ok());
  for (const char* e : {"ana", "ben", "chie"}) Ok(engine->Join(e));
  Ok(engine->Start());
  ScoreTheGeneration(&*engine);
  ASSERT_TRUE(engine->learning());
  Ok(engine->Close());
  EXPECT_FALSE(engine->learning());
  EXPECT_FALSE(engine->LessonToLearn());
  EXPECT_EQ(Refused(engine->MachineLearned(0, nullptr)).code, protocol::ErrorCode::kConflict);
}

TEST(SemiInteractiveTest, LearningIsJournaledWithoutItsLessonAndOldSessionsLearnedAtOnce) {
  auto lesson = std::make_shared<ScriptedScorer::CountedLesson>();
  const std::string text = CommandToJson(MachineLearnedCommand{3, lesson});
  EXPECT_EQ(json::parse(text), json::parse(R"({"op": "machine_learned", "generation": 3})"));
  auto read = CommandFromJson(text);
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  const auto& back = std::get<MachineLearnedCommand>(*read);
  EXPECT_EQ(back.generation, 3);
  EXPECT_FALSE(back.lesson) << "replay learns again";
  EXPECT_FALSE(CommandFromJson(R"({"op": "machine_learned"})").ok());

  SessionConfig c = MachineConfigured(1);
  c.machine.wait_for_learning = true;
  auto config = ConfigFromJson(ConfigToJson(c));
  ASSERT_TRUE(config.ok());
  EXPECT_TRUE(config->machine.wait_for_learning);
  json old = json::parse(ConfigToJson(c));
  old["machine"].erase("wait_for_learning");
  auto before = ConfigFromJson(old.dump());
  ASSERT_TRUE(before.ok());
  EXPECT_FALSE(before->machine.wait_for_learning);
}

TEST(SemiInteractiveTest, BadMachineSettingsAreNamed) {
  SessionConfig c = MachineConfigured(1);
  auto none = SessionEngine::Create("s1", Space(), c);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().where, "machine");
  c.machine.threshold = 0.0;
  auto zero = SessionEngine::Create("s1", Space(), c, {}, std::make_shared<ScriptedScorer>(false));
  ASSERT_FALSE(zero.ok());
  EXPECT_EQ(zero.error().where, "machine.threshold");
  c.machine.threshold = 0.5;
  c.machine.min_share = 1.5;
  auto share = SessionEngine::Create("s1", Space(), c, {}, std::make_shared<ScriptedScorer>(false));
  ASSERT_FALSE(share.ok());
  EXPECT_EQ(share.error().where, "machine.min_share");
  c.machine.min_share = 0.2;
  c.machine.pool = 0;
  auto pool = SessionEngine::Create("s1", Space(), c, {}, std::make_shared<ScriptedScorer>(false));
  ASSERT_FALSE(pool.ok());
  EXPECT_EQ(pool.error().where, "machine.pool");
  c.machine.pool = 4;
  c.machine.ahead = 51;
  auto ahead = SessionEngine::Create("s1", Space(), c, {}, std::make_shared<ScriptedScorer>(false));
  ASSERT_FALSE(ahead.ok());
  EXPECT_EQ(ahead.error().where, "machine.ahead");
}

// The mean over a generation's candidates of what the panel's truth gives them.
double MeanTruth(const SessionEngine& engine) {
  double sum = 0.0;
  for (const auto& [cid, genome] : engine.candidates()) sum += Truth(genome, 0) + Truth(genome, 1);
  return sum / static_cast<double>(2 * engine.candidates().size());
}

TEST(SemiInteractiveTest, OnceItHasLearnedTheMachineChoosesEachGenerationFromALargerPool) {
  // The same session with and without a pool: generation 0 is evolution's own in both; from
  // generation 1 on, the pooled one is made of what the machine rates highest, so what humans
  // are shown is better by the panel's own truth.
  auto run = [](int pool, std::vector<double>* means) {
    SessionConfig c = MachineConfigured(3);
    c.machine.threshold = 1.0;  // humans keep scoring everything: only the pool differs
    c.machine.pool = pool;
    c.generations = 3;
    auto engine = SessionEngine::Create("s1", Space(), c, {}, std::make_shared<ScriptedScorer>(false));
    ASSERT_TRUE(engine.ok()) << engine.error().ToString();
    for (const char* e : {"ana", "ben", "chie"}) Ok(engine->Join(e));
    Ok(engine->Start());
    int n = 0;
    while (engine->phase() == Phase::kRunning) {
      means->push_back(MeanTruth(*engine));
      EXPECT_EQ(engine->candidates().size(), 10u) << "the pool never changes the population";
      for (const char* e : {"ana", "ben", "chie"}) {
        const std::vector<std::string> order = *engine->OrderOf(e);
        for (const std::string& cid : order) {
          const Genome& g = *engine->GenomeOf(cid);
          Ok(engine->Score(e, ScoreFor(cid, "k" + std::to_string(n++), Truth(g, 0), Truth(g, 1))));
        }
      }
    }
  };
  std::vector<double> plain, pooled;
  run(1, &plain);
  run(8, &pooled);
  ASSERT_EQ(plain.size(), 3u);
  ASSERT_EQ(pooled.size(), 3u);
  EXPECT_EQ(pooled[0], plain[0]) << "nothing learned yet: no choice";
  EXPECT_GT(pooled[1], plain[1] + 1.0);
  EXPECT_GT(pooled[2], plain[2] + 1.0);
}

TEST(SemiInteractiveTest, BreedingAheadShowsWhatTheMachineRatesHigherAndNothingScoredAgain) {
  // Humans score everything (threshold 1); the machine knows the panel's truth. With `ahead`,
  // evolution goes on on its upper bounds for that many generations before one is shown.
  struct Shown {
    std::vector<double> best_bound;  // per generation from 1: the highest among its candidates
    std::vector<int> seen_before;    // per generation from 1: candidates scored in an earlier one
  };
  auto run = [](int ahead) {
    SessionConfig c = MachineConfigured(3);
    c.machine.threshold = 1.0;
    c.machine.pool = 4;
    c.machine.ahead = ahead;
    c.generations = 3;
    auto scorer = std::make_shared<ScriptedScorer>(false);
    auto engine = SessionEngine::Create("s1", Space(), c, {}, scorer);
    EXPECT_TRUE(engine.ok()) << engine.error().ToString();
    Shown shown;
    std::set<Genome> scored;
    for (const char* e : {"ana", "ben", "chie"}) Ok(engine->Join(e));
    Ok(engine->Start());
    int n = 0;
    while (engine->phase() == Phase::kRunning) {
      EXPECT_EQ(engine->candidates().size(), 10u) << "breeding ahead never changes the population";
      if (engine->generation() > 0) {
        double best = -1e9;
        int again = 0;
        for (const auto& [cid, genome] : engine->candidates()) {
          const MachineEstimate e = *scorer->Estimate(genome);
          best = std::max(best, 0.5 * (e.mean[0] + e.spread[0] + e.mean[1] + e.spread[1]));
          again += scored.count(genome) ? 1 : 0;
        }
        shown.best_bound.push_back(best);
        shown.seen_before.push_back(again);
      }
      for (const auto& [cid, genome] : engine->candidates()) scored.insert(genome);
      for (const char* e : {"ana", "ben", "chie"}) {
        const std::vector<std::string> order = *engine->OrderOf(e);
        for (const std::string& cid : order) {
          const Genome& g = *engine->GenomeOf(cid);
          Ok(engine->Score(e, ScoreFor(cid, "k" + std::to_string(n++), Truth(g, 0), Truth(g, 1))));
        }
      }
    }
    return shown;
  };
  const Shown one_pool = run(0), ahead = run(8);
  ASSERT_EQ(one_pool.best_bound.size(), 2u);
  ASSERT_EQ(ahead.best_bound.size(), 2u);
  for (std::size_t g = 0; g < 2; ++g) {
    // Generation 1 starts from the same first pool in both, and what is bred ahead adds to it;
    // generation 2 carries that lead on.
    EXPECT_GE(ahead.best_bound[g], one_pool.best_bound[g]) << "generation " << g + 1;
    EXPECT_LE(ahead.seen_before[g], 1) << "only the elite is shown again, generation " << g + 1;
  }
  EXPECT_GT(ahead.best_bound[0] + ahead.best_bound[1],
            one_pool.best_bound[0] + one_pool.best_bound[1]);
  EXPECT_EQ(run(8).best_bound, ahead.best_bound) << "the same seed chooses the same";
}

TEST(SemiInteractiveTest, BreedingAheadIsJournaledAndOldSessionsChoseFromOnePool) {
  SessionConfig c = MachineConfigured(1);
  c.machine.ahead = 8;
  auto config = ConfigFromJson(ConfigToJson(c));
  ASSERT_TRUE(config.ok());
  EXPECT_EQ(config->machine.ahead, 8);
  json old = json::parse(ConfigToJson(c));
  old["machine"].erase("ahead");
  auto before = ConfigFromJson(old.dump());
  ASSERT_TRUE(before.ok());
  EXPECT_EQ(before->machine.ahead, 0);
}

// Each member rates as a hash of their own name and the genome: members who agree with nobody,
// a panel that cannot tell any candidates apart.
int NoiseRating(const char* member, const Genome& g, std::size_t criterion) {
  std::uint64_t h = 0x84222325cbf29ce4ull + criterion;
  for (const char* c = member; *c; ++c) h = (h ^ static_cast<std::uint64_t>(*c)) * 0x100000001b3ull;
  for (space::ElementId e : g) h = (h ^ static_cast<std::uint64_t>(e)) * 0x100000001b3ull;
  return 1 + static_cast<int>((h >> 29) % 10);
}

SessionConfig VaryingWhenIndistinct(std::uint64_t seed) {
  SessionConfig c = TrustedLikeARater(seed);
  c.machine.vary_when_indistinct = true;
  c.machine.pool = 4;
  c.machine.ahead = 2;
  return c;
}

TEST(SemiInteractiveTest, AnIndistinctPanelIsShownFewerAndMoreVariedCandidates) {
  SessionConfig c = VaryingWhenIndistinct(5);
  c.machine.distinct_floor = true;
  auto engine =
      SessionEngine::Create("s1", Space(), c, {}, std::make_shared<ScriptedScorer>(false, false));
  ASSERT_TRUE(engine.ok()) << engine.error().ToString();
  Play(&*engine, NoiseRating);
  const std::vector<MachineGeneration>& log = engine->machine_log();
  ASSERT_EQ(log.size(), 9u);
  const auto& history = engine->history();
  bool seen_varied = false;
  int apart = 0, pairs = 0;
  for (std::size_t g = 1; g < log.size(); ++g) {
    EXPECT_EQ(log[g].varied, log[g - 1].panel_indistinct) << "generation " << g;
    EXPECT_EQ(history[g].size(), log[g].varied ? 5u : 10u) << "generation " << g;
    EXPECT_FALSE(log[g].trusted) << "with the floor, beating members who agree with nobody "
                                    "earns nothing";
    if (!log[g].varied) continue;
    seen_varied = true;
    // Candidates that differ from each other in every evolving limb (both, here), mostly.
    for (std::size_t a = 0; a < history[g].size(); ++a)
      for (std::size_t b = a + 1; b < history[g].size(); ++b) {
        const Genome& x = history[g][a].genome;
        const Genome& y = history[g][b].genome;
        apart += x[0] != y[0] && x[1] != y[1] ? 1 : 0;
        ++pairs;
      }
  }
  EXPECT_GE(2 * apart, pairs);
  EXPECT_TRUE(seen_varied);
}

TEST(SemiInteractiveTest, VaryingWhenIndistinctIsJournaledAndReplaysTheSame) {
  ASSERT_TRUE(PlayedTwiceAlike(VaryingWhenIndistinct(9), NoiseRating).ok());
  const json config = json::parse(ConfigToJson(VaryingWhenIndistinct(9)));
  EXPECT_EQ(config["machine"]["indistinct"], "vary");
  auto read = ConfigFromJson(config.dump());
  ASSERT_TRUE(read.ok());
  EXPECT_TRUE(read->machine.vary_when_indistinct);
  EXPECT_FALSE(read->machine.distinct_floor);
  SessionConfig floored = VaryingWhenIndistinct(9);
  floored.machine.distinct_floor = true;
  floored.machine.trust_items = 30;
  floored.machine.elite_by_people = true;
  const json written = json::parse(ConfigToJson(floored));
  EXPECT_EQ(written["machine"]["indistinct"], "vary_and_floor");
  EXPECT_EQ(written["machine"]["trust_items"], 30);
  EXPECT_EQ(written["machine"]["elite"], "people");
  auto again = ConfigFromJson(written.dump());
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again->machine.vary_when_indistinct && again->machine.distinct_floor &&
              again->machine.elite_by_people);
  EXPECT_EQ(again->machine.trust_items, 30);
  // Sessions journaled before have no such field and breed as they did.
  EXPECT_FALSE(json::parse(ConfigToJson(TrustedLikeARater(9)))["machine"].contains("indistinct"));
  json old = config;
  old["machine"].erase("indistinct");
  auto legacy = ConfigFromJson(old.dump());
  ASSERT_TRUE(legacy.ok());
  EXPECT_FALSE(legacy->machine.vary_when_indistinct);
  auto before = SessionEngine::Create("s1", Space(), *legacy, {},
                                      std::make_shared<ScriptedScorer>(false, false));
  ASSERT_TRUE(before.ok());
  Play(&*before, NoiseRating);
  for (const auto& generation : before->history()) EXPECT_EQ(generation.size(), 10u);
}

TEST(SemiInteractiveTest, TrustPooledByCandidatesIsJudgedOnEnoughOfThem) {
  SessionConfig c = TrustedLikeARater(5);
  c.generations = 14;
  c.machine.trust_items = 30;
  auto engine =
      SessionEngine::Create("s1", Space(), c, {}, std::make_shared<ScriptedScorer>(false, false));
  ASSERT_TRUE(engine.ok());
  Play(&*engine, MemberRating);
  const std::vector<MachineGeneration>& log = engine->machine_log();
  int all = 0;
  bool trusted = false;
  for (std::size_t g = 1; g < log.size(); ++g) {
    all += log[g].held_out;
    trusted = trusted || log[g].trusted;
    // The newest generations holding 30 together, however few each one gives.
    if (all >= 30) {
      EXPECT_GE(log[g].pooled, 30) << "generation " << g;
    } else {
      EXPECT_EQ(log[g].pooled, all) << "generation " << g;
    }
  }
  EXPECT_TRUE(trusted);
  EXPECT_TRUE(log.back().trusted) << "judged on enough candidates, and still as good";
}

TEST(SemiInteractiveTest, TheEliteArePeoplesBestWhenSoSet) {
  SessionConfig c = VaryingWhenIndistinct(7);
  c.machine.vary_when_indistinct = false;
  c.machine.elite_by_people = true;
  auto engine =
      SessionEngine::Create("s1", Space(), c, {}, std::make_shared<ScriptedScorer>(false, false));
  ASSERT_TRUE(engine.ok());
  Play(&*engine, MemberRating);
  // Every generation bred ahead shows the genome people scored highest so far (its latest
  // score; the first scored of equals).
  const auto& history = engine->history();
  std::map<Genome, double> latest;
  std::vector<Genome> first_scored;
  for (std::size_t g = 1; g < history.size(); ++g) {
    for (const CandidateResult& r : history[g - 1]) {
      if (r.machine) continue;
      if (latest.emplace(r.genome, r.fitness).second) first_scored.push_back(r.genome);
      latest[r.genome] = r.fitness;
    }
    const Genome* best = &first_scored.front();
    for (const Genome& x : first_scored)
      if (latest[x] > latest[*best]) best = &x;
    bool shown = false;
    for (const CandidateResult& r : history[g]) shown = shown || r.genome == *best;
    EXPECT_TRUE(shown) << "generation " << g;
  }
}

// The machine's most hopeful estimate of a genome, as breeding ranks it (the mean over the
// criteria of the scripted prediction plus spread).
double ScriptedUpperBound(const Genome& g) {
  return 0.5 * (Truth(g, 0) + Truth(g, 1)) + 0.1 * static_cast<double>(g.front() % 7);
}

TEST(SemiInteractiveTest, ScreeningShowsTheFarChildrenTheMachineRatesHighest) {
  // The same session with and without screening: its varied generations' far children are then
  // the machine's highest bounds of many, so its candidates rate higher; unvaried ones alike.
  double mean[2] = {0.0, 0.0};
  for (int screen : {0, 16}) {
    SessionConfig c = VaryingWhenIndistinct(5);
    c.machine.screen = screen;
    auto engine = Played(c, NoiseRating);
    ASSERT_TRUE(engine.ok());
    const auto& log = engine->machine_log();
    const auto& history = engine->history();
    int n = 0;
    for (std::size_t g = 1; g < log.size(); ++g) {
      if (!log[g].varied) continue;
      EXPECT_EQ(history[g].size(), 5u) << "as many as without screening";
      std::set<Genome> distinct;
      for (const CandidateResult& r : history[g]) {
        mean[screen > 0] += ScriptedUpperBound(r.genome);
        ++n;
        EXPECT_TRUE(distinct.insert(r.genome).second) << "never the same genome twice";
      }
    }
    ASSERT_GT(n, 0) << "some generations were varied";
    mean[screen > 0] /= n;
  }
  EXPECT_GT(mean[1], mean[0] + 0.5);
}

TEST(SemiInteractiveTest, ScreeningIsJournaledAndReplaysTheSame) {
  SessionConfig c = VaryingWhenIndistinct(9);
  c.machine.screen = 16;
  ASSERT_TRUE(PlayedTwiceAlike(c, NoiseRating).ok());
  const json written = json::parse(ConfigToJson(c));
  EXPECT_EQ(written["machine"]["screen"], 16);
  auto read = ConfigFromJson(written.dump());
  ASSERT_TRUE(read.ok());
  EXPECT_EQ(read->machine.screen, 16);
  // Sessions journaled before screening have no such field and show far children as bred.
  EXPECT_FALSE(json::parse(ConfigToJson(VaryingWhenIndistinct(9)))["machine"].contains("screen"));
  json old = written;
  old["machine"].erase("screen");
  auto legacy = ConfigFromJson(old.dump());
  ASSERT_TRUE(legacy.ok());
  EXPECT_EQ(legacy->machine.screen, 0);
}

}  // namespace
TEST(SemiInteractiveTest, TrustOnFitnessIsJournaledMeasuredAndReplaysTheSame) {
  SessionConfig c = TrustedLikeARater(5);
  c.generations = 10;
  c.machine.trust_items = 30;
  c.machine.trust_on_fitness = true;
  auto a = PlayedTwiceAlike(c, MemberRating);
  ASSERT_TRUE(a.ok());
  bool measured = false;
  for (const MachineGeneration& m : a->machine_log())
    if (m.pooled >= 20) {
      measured = true;
      EXPECT_TRUE(m.fitness_agreement && m.fitness_typical_rater) << "generation " << m.generation;
      const json record = TrustMeasuresJson(m, c.machine);
      EXPECT_TRUE(record["fitness"]["agreement"].is_number());
      EXPECT_TRUE(record["fitness"]["typical_rater"].is_number());
    }
  EXPECT_TRUE(measured);
  const json written = json::parse(ConfigToJson(c));
  EXPECT_EQ(written["machine"]["trust_on"], "fitness");
  auto read = ConfigFromJson(written.dump());
  ASSERT_TRUE(read.ok());
  EXPECT_TRUE(read->machine.trust_on_fitness);
  // Sessions journaled before have no such field, are judged on every criterion and say
  // nothing of fitness.
  json old = written;
  old["machine"].erase("trust_on");
  auto legacy = ConfigFromJson(old.dump());
  ASSERT_TRUE(legacy.ok());
  EXPECT_FALSE(legacy->machine.trust_on_fitness);
  EXPECT_FALSE(TrustMeasuresJson(MachineGeneration{}, legacy->machine).contains("fitness"));
}

TEST(SemiInteractiveTest, TheFirstBredGenerationIsVariedWhenSoSet) {
  // A panel that tells candidates apart: only `vary_first` makes generation 1 varied.
  for (bool vary_first : {false, true}) {
    SessionConfig c = VaryingWhenIndistinct(5);
    c.machine.vary_first = vary_first;
    auto engine = Played(c, MemberRating);
    ASSERT_TRUE(engine.ok());
    const auto& log = engine->machine_log();
    const auto& history = engine->history();
    ASSERT_GT(log.size(), 2u);
    EXPECT_FALSE(log[0].varied);
    EXPECT_EQ(log[1].varied, vary_first);
    EXPECT_EQ(history[1].size() < history[0].size(), vary_first);
  }
  SessionConfig c = VaryingWhenIndistinct(5);
  c.machine.vary_first = true;
  const json written = json::parse(ConfigToJson(c));
  EXPECT_EQ(written["machine"]["vary_first"], true);
  auto read = ConfigFromJson(written.dump());
  ASSERT_TRUE(read.ok());
  EXPECT_TRUE(read->machine.vary_first);
  // Sessions journaled before have no such field and show the first bred generation in full.
  EXPECT_FALSE(
      json::parse(ConfigToJson(VaryingWhenIndistinct(5)))["machine"].contains("vary_first"));
}

// Members who see the panel's truth through much noise of their own: they barely agree with
// each other, the machine that knows the truth agrees with their trimmed mean better.
int FaintMemberRating(const char* member, const Genome& g, std::size_t criterion) {
  std::uint64_t h = 0x9e3779b97f4a7c15ull + criterion;
  for (const char* c = member; *c; ++c) h = (h ^ static_cast<std::uint64_t>(*c)) * 0x100000001b3ull;
  for (space::ElementId e : g) h = (h ^ static_cast<std::uint64_t>(e)) * 0x100000001b3ull;
  const int off = static_cast<int>((h >> 23) % 15) - 7;
  return std::clamp(Truth(g, criterion) + off, 1, 10);
}

TEST(SemiInteractiveTest, AVariedGenerationTheMachineIsTrustedWithIsInFullWhenSoSet) {
  for (bool full : {false, true}) {
    SessionConfig c = VaryingWhenIndistinct(5);
    c.generations = 14;
    c.machine.trust_items = 30;
    c.machine.trust_on_fitness = true;
    c.machine.full_when_trusted = full;
    auto engine = Played(c, FaintMemberRating);
    ASSERT_TRUE(engine.ok());
    const auto& log = engine->machine_log();
    const auto& history = engine->history();
    int trusted_and_varied = 0;
    for (std::size_t g = 1; g < log.size(); ++g) {
      if (!log[g].varied) continue;
      const bool in_full = history[g].size() == static_cast<std::size_t>(c.population);
      EXPECT_EQ(in_full, full && log[g].trusted) << "generation " << g;
      trusted_and_varied += log[g].trusted ? 1 : 0;
    }
    EXPECT_GT(trusted_and_varied, 0) << "some varied generations were the machine's";
  }
  SessionConfig c = VaryingWhenIndistinct(5);
  c.machine.full_when_trusted = true;
  const json written = json::parse(ConfigToJson(c));
  EXPECT_EQ(written["machine"]["full_when_trusted"], true);
  auto read = ConfigFromJson(written.dump());
  ASSERT_TRUE(read.ok());
  EXPECT_TRUE(read->machine.full_when_trusted);
  EXPECT_FALSE(
      json::parse(ConfigToJson(VaryingWhenIndistinct(5)))["machine"].contains("full_when_trusted"));
}

}  // namespace odori::session
