#include "server/session/session_engine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "server/session/session_command.h"
#include "tests/server/session/engine_testing.h"

namespace odori::session {
namespace {

using nlohmann::json;
using protocol::ErrorCode;
using namespace testing;  // NOLINT(google-build-using-namespace)

// A scripted evaluator: scores depend on the candidate's genome and the evaluator only.
int Taste(const Genome& g, int evaluator, int salt) {
  std::uint64_t h = static_cast<std::uint64_t>(evaluator * 31 + salt);
  for (space::ElementId e : g) h = h * 1000003u + static_cast<std::uint64_t>(e);
  return 1 + static_cast<int>(h % 10);
}

// Plays a whole session: three evaluators (one joins after the start) score everything.
// Returns every event, and the digest after each.
std::pair<Events, std::vector<std::uint64_t>> PlaySession(SessionEngine* engine) {
  Events all;
  std::vector<std::uint64_t> digests;
  auto take = [&](Events events) {
    for (SessionEvent& e : events) {
      all.push_back(std::move(e));
      digests.push_back(engine->Digest());
    }
  };
  take(Ok(engine->Join("ana")));
  take(Ok(engine->Join("ben")));
  take(Ok(engine->Start()));
  take(Ok(engine->Join("chie")));
  const std::vector<std::string> panel = {"ana", "ben", "chie"};
  int n = 0;
  while (engine->phase() == Phase::kRunning) {
    const int generation = engine->generation();
    for (std::size_t e = 0; e < panel.size(); ++e) {
      const std::vector<std::string> order = *engine->OrderOf(panel[e]);
      for (const std::string& cid : order) {
        const Genome& genome = *engine->GenomeOf(cid);
        take(Ok(engine->Score(panel[e], ScoreFor(cid, "k" + std::to_string(n++),
                                                 Taste(genome, static_cast<int>(e), 1),
                                                 Taste(genome, static_cast<int>(e), 2)))));
        if (engine->generation() != generation) break;
      }
      if (engine->generation() != generation) break;
    }
  }
  return {all, digests};
}

TEST(SessionEngineTest, AWholeSessionRunsItsGenerations) {
  auto engine = SessionEngine::Create("s1", Space(), Config());
  ASSERT_TRUE(engine.ok()) << engine.error().ToString();
  const auto [events, digests] = PlaySession(&*engine);
  EXPECT_EQ(engine->phase(), Phase::kFinished);
  ASSERT_EQ(engine->history().size(), 3u);
  for (const auto& generation : engine->history()) {
    ASSERT_EQ(generation.size(), 6u);
    for (const CandidateResult& r : generation) ASSERT_EQ(r.criteria[0].count, 3);
    // Best first.
    for (std::size_t i = 1; i < generation.size(); ++i)
      EXPECT_GE(generation[i - 1].fitness, generation[i].fitness);
  }
  // Events are numbered 1, 2, 3, ... without a gap.
  for (std::size_t i = 0; i < events.size(); ++i)
    EXPECT_EQ(events[i].seq, static_cast<std::int64_t>(i + 1));
  EXPECT_EQ(events.back().name, "session.finished");
  int generations_started = 0, completed = 0, assigned = 0;
  for (const SessionEvent& e : events) {
    generations_started += e.name == "generation.started";
    completed += e.name == "generation.completed";
    assigned += e.name == "candidates.assigned";
    if (e.name == "candidates.assigned") {
      EXPECT_FALSE(e.evaluator.empty());
    }
  }
  EXPECT_EQ(generations_started, 3);
  EXPECT_EQ(completed, 3);
  EXPECT_EQ(assigned, 9);  // three evaluators, three generations
  // The final score follows the paper's rule.
  const json done = json::parse(
      events[static_cast<std::size_t>(std::find_if(events.begin(), events.end(),
                                                   [](const SessionEvent& e) {
                                                     return e.name == "generation.completed";
                                                   }) -
                                      events.begin())]
          .data_json);
  const CandidateResult& first = engine->history()[0][0];
  EXPECT_EQ(done["results"][0]["candidate"], first.candidate);
  EXPECT_DOUBLE_EQ(done["results"][0]["criteria"]["innovation"]["final"].get<double>(),
                   first.criteria[1].final);
}

TEST(SessionEngineTest, ReplayingTheSameCommandsGivesTheSameStateAfterEveryEvent) {
  auto a = SessionEngine::Create("s1", Space(), Config(11));
  auto b = SessionEngine::Create("s1", Space(), Config(11));
  const auto [events_a, digests_a] = PlaySession(&*a);
  const auto [events_b, digests_b] = PlaySession(&*b);
  ASSERT_EQ(events_a.size(), events_b.size());
  for (std::size_t i = 0; i < events_a.size(); ++i) {
    EXPECT_EQ(events_a[i].name, events_b[i].name);
    EXPECT_EQ(events_a[i].data_json, events_b[i].data_json);
    EXPECT_EQ(digests_a[i], digests_b[i]) << "first divergence at event " << i + 1;
  }
  auto c = SessionEngine::Create("s1", Space(), Config(12));
  const auto [events_c, digests_c] = PlaySession(&*c);
  EXPECT_NE(digests_a.back(), digests_c.back());
}

TEST(SessionEngineTest, TheDigestTellsScoresApart) {
  auto a = SessionEngine::Create("s1", Space(), Config());
  auto b = SessionEngine::Create("s1", Space(), Config());
  for (auto* e : {&*a, &*b}) {
    Ok(e->Join("ana"));
    Ok(e->Start());
  }
  const std::string first = a->OrderOf("ana")->front();
  Ok(a->Score("ana", ScoreFor(first, "k1", 5, 6)));
  Ok(b->Score("ana", ScoreFor(first, "k1", 5, 6)));
  EXPECT_EQ(a->Digest(), b->Digest());
  const std::string second = a->OrderOf("ana")->at(1);
  Ok(a->Score("ana", ScoreFor(second, "k2", 5, 6)));
  Ok(b->Score("ana", ScoreFor(second, "k2", 5, 7)));  // one value differs
  EXPECT_NE(a->Digest(), b->Digest());
}

TEST(SessionEngineTest, ScoresAreCheckedAndIdempotent) {
  auto engine = SessionEngine::Create("s1", Space(), Config());
  ASSERT_TRUE(engine.ok());
  Ok(engine->Join("ana"));
  EXPECT_EQ(Refused(engine->Score("ana", ScoreFor("g0c0", "k1", 5, 5))).code, ErrorCode::kConflict);
  Ok(engine->Start());
  EXPECT_EQ(Refused(engine->Start()).code, ErrorCode::kConflict);
  const std::string c0 = engine->OrderOf("ana")->front();
  const std::uint64_t before = engine->Digest();
  EXPECT_EQ(Refused(engine->Score("zed", ScoreFor(c0, "k1", 5, 5))).code, ErrorCode::kForbidden);
  EXPECT_EQ(Refused(engine->Score("ana", ScoreFor("g9c9", "k1", 5, 5))).code, ErrorCode::kNotFound);
  Refusal r = Refused(engine->Score("ana", ScoreFor(c0, "k1", 11, 5)));
  EXPECT_EQ(r.code, ErrorCode::kBadRequest);
  EXPECT_EQ(r.field, "scores.basic feature retention");
  protocol::ScoreSubmit partial = ScoreFor(c0, "k1", 5, 5);
  partial.scores.pop_back();
  EXPECT_EQ(Refused(engine->Score("ana", partial)).field, "scores.innovation");
  protocol::ScoreSubmit unknown = ScoreFor(c0, "k1", 5, 5);
  unknown.scores.push_back({"elegance", 5});
  EXPECT_EQ(Refused(engine->Score("ana", unknown)).field, "scores.elegance");
  EXPECT_EQ(engine->Digest(), before);  // refusals changed nothing

  const auto accepted = Ok(engine->Score("ana", ScoreFor(c0, "k1", 8, 3)));
  ASSERT_EQ(accepted.size(), 1u);
  // The event's text is folded into the digest: it stays what journals were replayed with.
  EXPECT_EQ(accepted[0].data_json, nlohmann::json({{"evaluator", "ana"},
                                                   {"candidate", c0},
                                                   {"score_id", "k1"},
                                                   {"generation", 0},
                                                   {"done", 1},
                                                   {"of", engine->OrderOf("ana")->size()}})
                                       .dump());
  const std::uint64_t after = engine->Digest();
  EXPECT_TRUE(Ok(engine->Score("ana", ScoreFor(c0, "k1", 8, 3))).empty());  // resent
  EXPECT_EQ(engine->Digest(), after);
  EXPECT_EQ(Refused(engine->Score("ana", ScoreFor(c0, "k1", 9, 3))).code, ErrorCode::kConflict);
  EXPECT_EQ(Refused(engine->Score("ana", ScoreFor(c0, "k2", 9, 3))).code, ErrorCode::kConflict);

  Ok(engine->Pause());
  const std::string c1 = (*engine->OrderOf("ana"))[1];
  EXPECT_EQ(Refused(engine->Score("ana", ScoreFor(c1, "k3", 5, 5))).code, ErrorCode::kConflict);
  EXPECT_EQ(Refused(engine->Pause()).code, ErrorCode::kConflict);
  Ok(engine->Resume());
  EXPECT_EQ(Ok(engine->Score("ana", ScoreFor(c1, "k3", 5, 5))).size(), 1u);
  Ok(engine->Close());
  EXPECT_EQ(Refused(engine->Join("ben")).code, ErrorCode::kConflict);
  EXPECT_EQ(Refused(engine->Close()).code, ErrorCode::kConflict);
}

TEST(SessionEngineTest, EachEvaluatorGetsItsOwnOrder) {
  auto engine = SessionEngine::Create("s1", Space(), Config());
  ASSERT_TRUE(engine.ok());
  for (const char* who : {"ana", "ben", "chie", "dai"}) Ok(engine->Join(who));
  Ok(engine->Start());
  std::set<std::vector<std::string>> orders;
  for (const char* who : {"ana", "ben", "chie", "dai"}) {
    auto order = *engine->OrderOf(who);
    EXPECT_EQ(order.size(), 6u);
    orders.insert(order);
  }
  EXPECT_GT(orders.size(), 1u);
  EXPECT_TRUE(Ok(engine->Join("ana")).empty());  // joining again is a reconnection
}

TEST(SessionEngineTest, BadConfigurationsAreNamed) {
  SessionConfig c = Config();
  c.base = 999999;
  EXPECT_EQ(SessionEngine::Create("s", Space(), c).error().where, "base posture");
  c = Config();
  c.population = 1;
  EXPECT_EQ(SessionEngine::Create("s", Space(), c).error().where, "population");
  c = Config();
  c.criteria = {{"x", 5, 5}};
  EXPECT_FALSE(SessionEngine::Create("s", Space(), c).ok());
  c = Config();
  c.limbs = {};
  EXPECT_FALSE(SessionEngine::Create("s", Space(), c).ok());
}

}  // namespace
}  // namespace odori::session

namespace odori::session {
namespace {

// A screen that refuses every genome whose head element id is odd: evaluators must never be
// given such a candidate, however the evolution draws.
bool EvenHead(const Genome& g) { return g[0] % 2 == 0; }

TEST(SessionEngineTest, ABalanceFailingCandidateNeverReachesAnEvaluator) {
  SessionConfig c = Config(5);
  c.balance_check = true;
  c.generations = 4;
  ASSERT_FALSE(SessionEngine::Create("s1", Space(), c).ok()) << "the screen is required";
  if (!EvenHead(Space().FindPosture(c.base)->elements)) GTEST_SKIP() << "the base's head id is odd";
  auto engine = SessionEngine::Create("s1", Space(), c, EvenHead);
  ASSERT_TRUE(engine.ok()) << engine.error().ToString();
  const auto [events, digests] = PlaySession(&*engine);
  EXPECT_EQ(engine->phase(), Phase::kFinished);
  int redrawn = 0, candidates = 0;
  for (const SessionEvent& e : events) {
    if (e.name != "generation.started") continue;
    const json data = json::parse(e.data_json);
    redrawn += data["unbalanced_redrawn"].get<int>();
    for (const json& candidate : data["candidates"]) {
      ++candidates;
      EXPECT_EQ(candidate["elements"][0].get<space::ElementId>() % 2, 0) << candidate.dump();
    }
  }
  EXPECT_EQ(candidates, 4 * c.population);
  EXPECT_GT(redrawn, 0) << "the screen had something to refuse";
  // Only what was shown was scored.
  for (const auto& generation : engine->history())
    for (const CandidateResult& r : generation) EXPECT_TRUE(EvenHead(r.genome));

  // The same seed and screen replay to the same state.
  auto again = SessionEngine::Create("s1", Space(), c, EvenHead);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(PlaySession(&*again).second, digests);

  // A base posture that cannot stand is refused at creation, naming it.
  auto refused = SessionEngine::Create("s1", Space(), c, [](const Genome&) { return false; });
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().where, "base posture");
}

}  // namespace
}  // namespace odori::session

namespace odori::session {
namespace {

// Hidden items: a reference (the base posture) and repeats, given to each evaluator among its
// candidates. ana scores the reference low on retention, ben high; chie scores repeats far from
// its first scores.
std::pair<SessionEngine, std::vector<std::uint64_t>> PlayWithHiddenItems() {
  SessionConfig c = Config(3);
  c.reference = true;
  c.repeats = 1;
  auto created = SessionEngine::Create("s1", Space(), c);
  EXPECT_TRUE(created.ok());
  SessionEngine engine = std::move(*created);
  std::vector<std::uint64_t> digests;
  const std::vector<std::string> panel = {"ana", "ben", "chie"};
  for (const std::string& e : panel) Ok(engine.Join(e));
  Ok(engine.Start());
  std::map<std::string, std::map<Genome, int>> first;  // evaluator -> genome -> retention given
  int n = 0;
  while (engine.phase() == Phase::kRunning) {
    const int generation = engine.generation();
    const std::size_t population = engine.candidates().size();
    for (const std::string& e : panel) {
      const std::vector<std::string> order = *engine.OrderOf(e);
      EXPECT_EQ(order.size(), population + (generation == 0 ? 1 : 2)) << e;
      // An evaluator's hidden items are numbered in the order they were made: reference first.
      auto number = [](const std::string& cid) { return std::stoul(cid.substr(cid.find('c') + 1)); };
      std::size_t reference = SIZE_MAX;
      for (const std::string& cid : order)
        if (number(cid) >= population) reference = std::min(reference, number(cid));
      for (const std::string& cid : order) {
        const bool hidden = number(cid) >= population;
        const bool is_reference = hidden && number(cid) == reference;
        const Genome& g = *engine.GenomeOf(cid);
        int retention = Taste(g, 0, 1);
        if (is_reference) retention = e == "ana" ? 2 : 9;
        if (hidden && !is_reference)
          retention = e == "chie" ? (first[e].at(g) > 5 ? 1 : 10) : first[e].at(g);
        if (!hidden) first[e][g] = retention;
        Ok(engine.Score(e, ScoreFor(cid, "k" + std::to_string(n++), retention, Taste(g, 0, 2))));
        digests.push_back(engine.Digest());
        if (engine.generation() != generation) break;
      }
      if (engine.generation() != generation) break;
    }
  }
  return {std::move(engine), digests};
}

TEST(SessionEngineTest, HiddenReferencesAndRepeatsScreenEvaluatorsWithoutCountingTowardsFitness) {
  auto [engine, digests] = PlayWithHiddenItems();
  EXPECT_EQ(engine.phase(), Phase::kFinished);
  for (const auto& generation : engine.history()) {
    ASSERT_EQ(generation.size(), 6u) << "only the generation's candidates have results";
    for (const CandidateResult& r : generation) EXPECT_EQ(r.criteria[0].count, 3);
  }
  const EvaluatorChecks ana = engine.ChecksOf("ana"), ben = engine.ChecksOf("ben"),
                        chie = engine.ChecksOf("chie");
  EXPECT_EQ(ana.reference_shown, 3);
  EXPECT_EQ(ana.reference_low, 3);
  ASSERT_FALSE(ana.flags.empty());
  EXPECT_NE(ana.flags[0].find("hidden reference"), std::string::npos);
  EXPECT_EQ(ben.reference_low, 0);
  EXPECT_TRUE(ben.flags.empty()) << ben.flags[0];
  EXPECT_EQ(chie.repeats, 2);
  EXPECT_GT(chie.repeat_difference, 2.0);
  EXPECT_NE(chie.flags.back().find("repeated"), std::string::npos);
  EXPECT_EQ(ben.repeats, 2);

  // A hidden item is its evaluator's alone.
  SessionConfig c = Config(3);
  c.reference = true;
  auto other = SessionEngine::Create("s1", Space(), c);
  ASSERT_TRUE(other.ok());
  Ok(other->Join("ana"));
  Ok(other->Join("ben"));
  Ok(other->Start());
  std::string anas_hidden;
  const std::vector<std::string> anas = *other->OrderOf("ana");
  for (const std::string& cid : anas)
    if (std::stoul(cid.substr(cid.find('c') + 1)) >= other->candidates().size()) anas_hidden = cid;
  ASSERT_FALSE(anas_hidden.empty());
  EXPECT_EQ(Refused(other->Score("ben", ScoreFor(anas_hidden, "x1", 5, 5))).code,
            protocol::ErrorCode::kForbidden);

  // Everything follows from the seed and the commands.
  EXPECT_EQ(PlayWithHiddenItems().second, digests);
}

}  // namespace
}  // namespace odori::session

namespace odori::session {
namespace {

// Runs commands on the engine and keeps them, to replay them on another through the journal's
// text.
struct Recorder {
  SessionEngine* engine;
  std::vector<std::string> journal;
  std::vector<std::uint64_t> digests;

  std::variant<Events, Refusal> Run(const Command& command) {
    auto outcome = Apply(*engine, command);
    if (std::holds_alternative<Events>(outcome) && !std::get<Events>(outcome).empty()) {
      journal.push_back(CommandToJson(command));
      digests.push_back(engine->Digest());
    }
    return outcome;
  }
  // Replays the journal on a fresh engine of the same configuration: the same digest after
  // every command.
  void ExpectReplays(const SessionConfig& config) const {
    auto again = SessionEngine::Create("s1", Space(), config);
    ASSERT_TRUE(again.ok());
    for (std::size_t i = 0; i < journal.size(); ++i) {
      auto command = CommandFromJson(journal[i]);
      ASSERT_TRUE(command.ok()) << journal[i];
      Ok(Apply(*again, *command));
      EXPECT_EQ(again->Digest(), digests[i]) << "diverges at " << journal[i];
    }
  }
};

std::vector<std::string> EventNames(const Events& events) {
  std::vector<std::string> names;
  for (const SessionEvent& e : events) names.push_back(e.name);
  return names;
}

TEST(SessionEngineTest, ScoreIdsAreEachEvaluatorsOwn) {
  auto engine = SessionEngine::Create("s1", Space(), Config());
  ASSERT_TRUE(engine.ok());
  Recorder run{&*engine, {}, {}};
  Ok(run.Run(JoinCommand{"ana"}));
  Ok(run.Run(JoinCommand{"ben"}));
  Ok(run.Run(StartCommand{}));
  const std::vector<std::string> ana = *engine->OrderOf("ana"), ben = *engine->OrderOf("ben");
  // Two clients that number their own scores from 1 both start with "1".
  EXPECT_EQ(Ok(run.Run(ScoreCommand{"ana", ScoreFor(ana[0], "1", 7, 3)})).size(), 1u);
  EXPECT_EQ(Ok(run.Run(ScoreCommand{"ben", ScoreFor(ben[0], "1", 2, 9)})).size(), 1u);
  EXPECT_EQ(engine->ScoresBy("ana"), 1u);
  EXPECT_EQ(engine->ScoresBy("ben"), 1u);
  // Within one evaluator a score_id still names one score: sent again it is harmless, reused
  // for another score it is a conflict.
  EXPECT_TRUE(Ok(run.Run(ScoreCommand{"ana", ScoreFor(ana[0], "1", 7, 3)})).empty());
  const Refusal reused = Refused(run.Run(ScoreCommand{"ben", ScoreFor(ben[1], "1", 2, 9)}));
  EXPECT_EQ(reused.code, ErrorCode::kConflict);
  EXPECT_EQ(reused.field, "score_id");
  EXPECT_EQ(Ok(run.Run(ScoreCommand{"ben", ScoreFor(ben[1], "2", 2, 9)})).size(), 1u);
  run.ExpectReplays(Config());
}

TEST(SessionEngineTest, ARevokedEvaluatorNoLongerHoldsAGenerationBack) {
  auto engine = SessionEngine::Create("s1", Space(), Config());
  ASSERT_TRUE(engine.ok());
  Recorder run{&*engine, {}, {}};
  for (const char* who : {"ana", "ben", "chie"}) Ok(run.Run(JoinCommand{who}));
  Ok(run.Run(StartCommand{}));
  // ana scores two candidates and stops; ben and chie score everything.
  const std::vector<std::string> ana = *engine->OrderOf("ana");
  for (int i = 0; i < 2; ++i)
    Ok(run.Run(ScoreCommand{
        "ana", ScoreFor(ana[static_cast<std::size_t>(i)], "a" + std::to_string(i), 1, 1)}));
  int n = 0;
  for (const char* who : {"ben", "chie"}) {
    const std::vector<std::string> order = *engine->OrderOf(who);
    for (const std::string& c : order)
      Ok(run.Run(ScoreCommand{who, ScoreFor(c, "k" + std::to_string(n++), 8, 6)}));
  }
  ASSERT_EQ(engine->history().size(), 0u) << "the generation waits for ana";

  const Events revoked = Ok(run.Run(RevokeCommand{"ana"}));
  EXPECT_EQ(
      EventNames(revoked),
      (std::vector<std::string>{"evaluator.revoked", "generation.completed", "generation.started",
                                "candidates.assigned", "candidates.assigned"}));
  EXPECT_EQ(json::parse(revoked[0].data_json),
            json({{"evaluator", "ana"}, {"generation", 0}, {"set_aside", 2}}));
  // Her two scores of the generation do not count: each result is ben's and chie's alone.
  ASSERT_EQ(engine->history().size(), 1u);
  for (const CandidateResult& r : engine->history()[0]) {
    EXPECT_EQ(r.criteria[0].count, 2) << r.candidate;
    EXPECT_DOUBLE_EQ(r.criteria[0].final, 8.0) << r.candidate;
  }
  // They stay in the record, marked, and out of the panel's agreement.
  EXPECT_EQ(engine->ScoresBy("ana"), 2u);
  EXPECT_EQ(engine->revoked(), (std::map<std::string, int>{{"ana", 0}}));
  EXPECT_FALSE(engine->Counts("ana", 0));
  EXPECT_TRUE(engine->Counts("ben", 0));
  const auto ana_column =
      std::find(engine->panel().begin(), engine->panel().end(), "ana") - engine->panel().begin();
  for (const auto& row : engine->Ratings(0, 0))
    EXPECT_FALSE(row[static_cast<std::size_t>(ana_column)].has_value());
  // The next generation is not given to her, she cannot score or join again, and revoking
  // twice is refused.
  EXPECT_EQ(engine->generation(), 1);
  EXPECT_FALSE(engine->OrderOf("ana").has_value());
  EXPECT_EQ(Refused(run.Run(ScoreCommand{"ana", ScoreFor(ana[2], "a2", 5, 5)})).code,
            ErrorCode::kForbidden);
  EXPECT_EQ(Refused(run.Run(JoinCommand{"ana"})).code, ErrorCode::kForbidden);
  EXPECT_EQ(Refused(run.Run(RevokeCommand{"ana"})).code, ErrorCode::kConflict);
  run.ExpectReplays(Config());
}

TEST(SessionEngineTest, ARevocationWhilePausedCompletesTheGenerationOnResume) {
  SessionConfig config = Config();
  config.generations = 1;
  auto engine = SessionEngine::Create("s1", Space(), config);
  ASSERT_TRUE(engine.ok());
  Recorder run{&*engine, {}, {}};
  Ok(run.Run(JoinCommand{"ana"}));
  Ok(run.Run(JoinCommand{"ben"}));
  Ok(run.Run(StartCommand{}));
  int n = 0;
  const std::vector<std::string> order = *engine->OrderOf("ben");
  for (const std::string& c : order)
    Ok(run.Run(ScoreCommand{"ben", ScoreFor(c, "k" + std::to_string(n++), 4, 4)}));
  Ok(run.Run(PauseCommand{}));
  // Nothing completes while paused ...
  EXPECT_EQ(EventNames(Ok(run.Run(RevokeCommand{"ana"}))),
            (std::vector<std::string>{"evaluator.revoked"}));
  EXPECT_EQ(engine->phase(), Phase::kPaused);
  // ... and the generation completes (here the session finishes) once it resumes.
  EXPECT_EQ(
      EventNames(Ok(run.Run(ResumeCommand{}))),
      (std::vector<std::string>{"session.resumed", "generation.completed", "session.finished"}));
  run.ExpectReplays(config);
}

TEST(SessionEngineTest, AGenerationWhoseWholePanelIsRevokedWaitsForANewEvaluator) {
  auto engine = SessionEngine::Create("s1", Space(), Config());
  ASSERT_TRUE(engine.ok());
  Recorder run{&*engine, {}, {}};
  Ok(run.Run(JoinCommand{"ana"}));
  Ok(run.Run(StartCommand{}));
  Ok(run.Run(ScoreCommand{"ana", ScoreFor(engine->OrderOf("ana")->front(), "1", 9, 9)}));
  EXPECT_EQ(EventNames(Ok(run.Run(RevokeCommand{"ana"}))),
            (std::vector<std::string>{"evaluator.revoked"}));
  // An evaluator invited but never joined can be revoked too; it then cannot join.
  Ok(run.Run(RevokeCommand{"zed"}));
  EXPECT_EQ(Refused(run.Run(JoinCommand{"zed"})).code, ErrorCode::kForbidden);
  EXPECT_EQ(EventNames(Ok(run.Run(JoinCommand{"ben"}))),
            (std::vector<std::string>{"panel.joined", "candidates.assigned"}));
  int n = 0;
  const std::vector<std::string> order = *engine->OrderOf("ben");
  for (const std::string& c : order)
    Ok(run.Run(ScoreCommand{"ben", ScoreFor(c, "1" + std::to_string(n++), 3, 3)}));
  ASSERT_EQ(engine->history().size(), 1u);
  for (const CandidateResult& r : engine->history()[0]) EXPECT_EQ(r.criteria[0].count, 1);
  run.ExpectReplays(Config());
}

// A revision of one's own score within the open generation replaces it in everything that
// counts; a revision of another's, of a superseded version or of a completed generation is
// refused, and the whole run replays from its journal text.
TEST(SessionEngineTest, ARevisedScoreCountsOnceAsItsLatestVersion) {
  auto engine = SessionEngine::Create("s1", Space(), Config());
  ASSERT_TRUE(engine.ok());
  Recorder run{&*engine, {}, {}};
  Ok(run.Run(JoinCommand{"ana"}));
  Ok(run.Run(JoinCommand{"ben"}));
  Ok(run.Run(StartCommand{}));
  const std::vector<std::string> ana = *engine->OrderOf("ana"), ben = *engine->OrderOf("ben");
  Ok(run.Run(ScoreCommand{"ana", ScoreFor(ana[0], "a0", 2, 2)}));
  Ok(run.Run(ScoreCommand{"ben", ScoreFor(ben[0], "b0", 4, 4)}));

  // ana changes her mind about her first candidate: the event says so, her count stays.
  protocol::ScoreSubmit revision = ScoreFor(ana[0], "a0r", 9, 7);
  revision.revises = "a0";
  const Events revised = Ok(run.Run(ScoreCommand{"ana", revision}));
  ASSERT_EQ(revised.size(), 1u);
  EXPECT_EQ(json::parse(revised[0].data_json), json({{"evaluator", "ana"},
                                                     {"candidate", ana[0]},
                                                     {"score_id", "a0r"},
                                                     {"revises", "a0"},
                                                     {"generation", 0},
                                                     {"done", 1},
                                                     {"of", ana.size()}}));
  EXPECT_EQ(engine->DoneBy("ana"), 1u);
  EXPECT_EQ(engine->ScoresBy("ana"), 1u);
  // Sent again it is harmless; a revision of the superseded version, of ben's score, of a
  // score of another candidate or of nothing is refused.
  EXPECT_TRUE(Ok(run.Run(ScoreCommand{"ana", revision})).empty());
  protocol::ScoreSubmit stale = ScoreFor(ana[0], "a0s", 1, 1);
  stale.revises = "a0";
  EXPECT_EQ(Refused(run.Run(ScoreCommand{"ana", stale})).field, "revises");
  protocol::ScoreSubmit others = ScoreFor(ben[0], "a0o", 1, 1);
  others.revises = "b0";
  const Refusal not_hers = Refused(run.Run(ScoreCommand{"ana", others}));
  EXPECT_EQ(not_hers.code, ErrorCode::kNotFound);
  EXPECT_EQ(not_hers.field, "revises");
  protocol::ScoreSubmit elsewhere = ScoreFor(ana[1], "a0e", 1, 1);
  elsewhere.revises = "a0r";
  EXPECT_EQ(Refused(run.Run(ScoreCommand{"ana", elsewhere})).field, "candidate");
  // A revision of a revision is a third version; the last one counts.
  protocol::ScoreSubmit third = ScoreFor(ana[0], "a0t", 10, 6);
  third.revises = "a0r";
  Ok(run.Run(ScoreCommand{"ana", third}));

  // Both score everything else; the revised candidate's result rests on two scores, ana's
  // latest and ben's.
  int n = 1;
  for (std::size_t i = 1; i < ana.size(); ++i)
    Ok(run.Run(ScoreCommand{"ana", ScoreFor(ana[i], "a" + std::to_string(n++), 5, 5)}));
  const std::size_t ben_scores = ben.size();
  for (std::size_t i = 1; i < ben_scores; ++i)
    Ok(run.Run(ScoreCommand{"ben", ScoreFor(ben[i], "b" + std::to_string(n++), 5, 5)}));
  ASSERT_EQ(engine->history().size(), 1u);
  const auto result = std::find_if(engine->history()[0].begin(), engine->history()[0].end(),
                                   [&](const CandidateResult& r) { return r.candidate == ana[0]; });
  ASSERT_NE(result, engine->history()[0].end());
  const std::size_t ben_own =
      static_cast<std::size_t>(std::find(ben.begin(), ben.end(), ana[0]) - ben.begin());
  const int ben_retention = ben_own == 0 ? 4 : 5;
  EXPECT_EQ(result->criteria[0].count, 2);
  EXPECT_DOUBLE_EQ(result->criteria[0].final, (10 + ben_retention) / 2.0);
  // The panel's agreement sees the latest version too.
  const auto ana_column = static_cast<std::size_t>(
      std::find(engine->panel().begin(), engine->panel().end(), "ana") - engine->panel().begin());
  bool seen = false;
  for (const auto& row : engine->Ratings(0, 0))
    if (row[ana_column] == 10.0) seen = true;
  EXPECT_TRUE(seen);
  for (const auto& row : engine->Ratings(0, 0)) EXPECT_NE(row[ana_column], 2.0);

  // The generation has completed: its scores are final.
  protocol::ScoreSubmit late = ScoreFor(ana[0], "a0late", 1, 1);
  late.revises = "a0t";
  const Refusal closed = Refused(run.Run(ScoreCommand{"ana", late}));
  EXPECT_EQ(closed.code, ErrorCode::kGenerationClosed);
  EXPECT_EQ(closed.field, "revises");
  run.ExpectReplays(Config());
}

}  // namespace
}  // namespace odori::session
