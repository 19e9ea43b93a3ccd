// Routine sessions: people score routines composed by Softmax over Sarsa values, and their
// scores become the rewards the next round is composed from.
#include "server/session/routine_rounds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <nlohmann/json.hpp>

#include "server/session/session_command.h"
#include "server/session/session_engine.h"
#include "tests/server/session/engine_testing.h"

namespace odori::session {
namespace {

using nlohmann::json;
using namespace testing;  // NOLINT(google-build-using-namespace)

// The bundled space with `count` scored postures added (as finished sessions leave them),
// each the base posture with another head element, all scored alike.
space::DanceSpace ScoredSpace(int count) {
  space::DanceSpace s = Space();
  const space::Posture base = s.postures().front();
  const space::ElementTable& head = s.elements(0);
  for (int k = 0; k < count; ++k) {
    space::Posture p;
    p.id = s.NextId();
    p.name = "scored " + std::to_string(k);
    p.elements = base.elements;
    p.elements[0] = head.id(static_cast<std::size_t>(10 * k + 3));
    p.aesthetic = 6.0;
    s.AddPosture(p);
  }
  return s;
}

SessionConfig RoutineConfig(const space::DanceSpace& s, std::uint64_t seed = 4) {
  SessionConfig c;
  c.population = 8;
  c.generations = 6;
  c.seed = seed;
  c.base = s.postures().front().id;
  c.routines.enabled = true;
  c.routines.length = 4;
  c.routines.tau = 0.1;
  c.routines.alpha = 0.5;
  c.routines.warmup = 0;  // every posture alike at first: only the panel's scores tell them apart
  return c;
}

bool Contains(const Genome& routine, space::PostureId p) {
  return std::find(routine.begin(), routine.end(), p) != routine.end();
}

// Three evaluators who give a routine 10 on both criteria if it dances `favourite`, else 2;
// returns, per round, how many of its routines did.
std::vector<int> Play(SessionEngine* engine, space::PostureId favourite,
                      std::vector<std::uint64_t>* digests = nullptr) {
  for (const char* e : {"ana", "ben", "chie"}) Ok(engine->Join(e));
  Ok(engine->Start());
  std::vector<int> with;
  int n = 0;
  while (engine->phase() == Phase::kRunning) {
    with.push_back(static_cast<int>(std::count_if(
        engine->candidates().begin(), engine->candidates().end(),
        [&](const auto& c) { return Contains(c.second, favourite); })));
    for (const char* e : {"ana", "ben", "chie"}) {
      const std::vector<std::string> order = *engine->OrderOf(e);
      for (const std::string& cid : order) {
        const int v = Contains(*engine->GenomeOf(cid), favourite) ? 10 : 2;
        Ok(engine->Score(e, ScoreFor(cid, "k" + std::to_string(n++), v, v)));
        if (digests) digests->push_back(engine->Digest());
      }
    }
  }
  return with;
}

TEST(RoutineRoundsTest, RoutinesStartAtTheBaseAndAreMadeOfScoredPostures) {
  const space::DanceSpace s = ScoredSpace(5);
  auto engine = SessionEngine::Create("s1", s, RoutineConfig(s));
  ASSERT_TRUE(engine.ok()) << engine.error().ToString();
  for (const char* e : {"ana", "ben", "chie"}) Ok(engine->Join(e));
  const Events started = Ok(engine->Start());
  ASSERT_EQ(engine->candidates().size(), 8u);
  for (const auto& [cid, routine] : engine->candidates()) {
    ASSERT_EQ(routine.size(), 4u);
    EXPECT_EQ(routine.front(), s.postures().front().id);
    for (std::size_t i = 1; i < routine.size(); ++i) {
      const space::Posture* p = s.FindPosture(routine[i]);
      ASSERT_TRUE(p);
      EXPECT_TRUE(p->aesthetic) << "only scored postures are composed";
      EXPECT_NE(routine[i], routine[i - 1]) << "a posture does not follow itself";
    }
  }
  const auto event = std::find_if(started.begin(), started.end(), [](const SessionEvent& e) {
    return e.name == "generation.started";
  });
  ASSERT_NE(event, started.end());
  const json first = json::parse(event->data_json)["candidates"][0];
  EXPECT_EQ(first["postures"].get<Genome>(), engine->candidates()[0].second);
  ASSERT_EQ(first["steps"].size(), 4u);
  EXPECT_EQ(first["steps"][0].get<Genome>(), s.postures().front().elements);
  EXPECT_FALSE(first.contains("elements"));
}

TEST(RoutineRoundsTest, ThePanelsScoresMakeItsFavouriteRoutinesMoreLikely) {
  const space::DanceSpace s = ScoredSpace(6);
  const space::PostureId favourite = s.postures().back().id;
  auto engine = SessionEngine::Create("s1", s, RoutineConfig(s));
  ASSERT_TRUE(engine.ok()) << engine.error().ToString();
  const std::vector<int> with = Play(&*engine, favourite);
  ASSERT_EQ(with.size(), 6u);
  EXPECT_EQ(engine->phase(), Phase::kFinished);
  // Round 0 draws uniformly (about half of 3-step routines among 6 postures dance it); by the
  // last round nearly all do.
  EXPECT_LE(with.front(), 6);
  EXPECT_GE(with.back(), 7);
  EXPECT_GT(with.back(), with.front());
  // Moving to the favourite is worth more, on average over where the robot comes from, than
  // moving to any other posture.
  const learn::SarsaTable& q = engine->routine_rounds()->table();
  auto into = [&](learn::PostureKey to) {
    double sum = 0.0;
    int n = 0;
    for (const auto& [pair, value] : q.entries())
      if (pair.second == to) {
        sum += value.first;
        ++n;
      }
    return n ? sum / n : 0.0;
  };
  for (learn::PostureKey p : engine->routine_rounds()->postures())
    if (p != favourite) {
      EXPECT_GT(into(favourite), into(p));
    }
  // And the session's best routine dances it.
  EXPECT_TRUE(Contains(engine->history().back().front().genome, favourite));
}

TEST(RoutineRoundsTest, ARoutineSessionReplaysFromItsSeedAndItsSavedConfiguration) {
  const space::DanceSpace s = ScoredSpace(5);
  SessionConfig c = RoutineConfig(s, 11);
  c.routines.warmup = 50;
  auto read = ConfigFromJson(ConfigToJson(c));
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  EXPECT_TRUE(read->routines.enabled);
  EXPECT_EQ(read->routines.length, 4);
  EXPECT_EQ(read->routines.warmup, 50);
  auto a = SessionEngine::Create("s1", s, c);
  auto b = SessionEngine::Create("s1", s, *read);
  ASSERT_TRUE(a.ok() && b.ok());
  std::vector<std::uint64_t> da, db;
  Play(&*a, s.postures().back().id, &da);
  Play(&*b, s.postures().back().id, &db);
  EXPECT_EQ(da, db);
  // A posture session's configuration reads back without routines.
  auto plain = ConfigFromJson(ConfigToJson(Config()));
  ASSERT_TRUE(plain.ok());
  EXPECT_FALSE(plain->routines.enabled);
}

TEST(RoutineRoundsTest, WhatARoutineSessionCannotDoIsNamed) {
  const space::DanceSpace none = ScoredSpace(1);
  auto few = SessionEngine::Create("s1", none, RoutineConfig(none));
  ASSERT_FALSE(few.ok());
  EXPECT_EQ(few.error().where, "routines");
  EXPECT_NE(few.error().message.find("1 scored posture"), std::string::npos)
      << few.error().message;
  const space::DanceSpace s = ScoredSpace(4);
  SessionConfig c = RoutineConfig(s);
  c.machine.enabled = true;
  auto machine = SessionEngine::Create("s1", s, c);
  ASSERT_FALSE(machine.ok());
  EXPECT_EQ(machine.error().where, "machine");
  c = RoutineConfig(s);
  c.routines.length = 1;
  auto short_one = SessionEngine::Create("s1", s, c);
  ASSERT_FALSE(short_one.ok());
  EXPECT_EQ(short_one.error().where, "routines.length");
}

bool Has(const Events& events, const std::string& name) {
  return std::any_of(events.begin(), events.end(),
                     [&](const SessionEvent& e) { return e.name == name; });
}

// What the server saw dancing every unchecked routine: those `falls` names fell at 2.5 s.
RoutinesCheckedCommand Danced(const SessionEngine& engine, std::function<bool(const Genome&)> falls) {
  RoutinesCheckedCommand c{engine.generation(), {}};
  for (const auto& [cid, routine] : engine.Unchecked()) {
    const bool fell = falls(routine);
    c.checks.push_back({cid, fell, fell ? 2.5 : 0.0, fell ? "tilt" : "", {}, {}});
  }
  return c;
}

SessionConfig CheckedConfig(const space::DanceSpace& s) {
  SessionConfig c = RoutineConfig(s);
  c.population = 4;
  c.generations = 2;
  c.routines.check = true;
  return c;
}

TEST(RoutineRoundsTest, NobodySeesARoutineBeforeItIsDancedInPhysics) {
  const space::DanceSpace s = ScoredSpace(5);
  auto engine = SessionEngine::Create("s1", s, CheckedConfig(s));
  ASSERT_TRUE(engine.ok()) << engine.error().ToString();
  Ok(engine->Join("ana"));
  const Events started = Ok(engine->Start());
  EXPECT_TRUE(Has(started, "routines.checking"));
  EXPECT_FALSE(Has(started, "generation.started"));
  EXPECT_FALSE(Has(started, "candidates.assigned"));
  EXPECT_EQ(engine->Unchecked().size(), 4u);
  EXPECT_FALSE(engine->OrderOf("ana"));
  EXPECT_TRUE(engine->Withheld(engine->candidates()[0].first));
  // Someone joining now is given nothing either.
  EXPECT_FALSE(Has(Ok(engine->Join("ben")), "candidates.assigned"));
  EXPECT_EQ(Refused(engine->Score("ana", ScoreFor("g0c0", "k1", 5, 5))).code,
            protocol::ErrorCode::kForbidden);
  RoutinesCheckedCommand danced = Danced(*engine, [](const Genome&) { return false; });
  danced.checks[0].beat_alignment = 0.5;  // what physics measured of the first, kept beside
  danced.checks[0].foot_skating = 0.25;
  const std::uint64_t digest = engine->Digest();
  const Events checked = Ok(Apply(*engine, danced));
  EXPECT_TRUE(Has(checked, "routines.checked"));
  EXPECT_TRUE(Has(checked, "generation.started"));
  EXPECT_TRUE(engine->Unchecked().empty());
  ASSERT_EQ(engine->rhythms().size(), 1u);
  EXPECT_EQ(engine->rhythms().at(danced.checks[0].candidate).beat_alignment, 0.5);
  EXPECT_EQ(engine->rhythms().at(danced.checks[0].candidate).foot_skating, 0.25);
  // The figures change nothing the session does: the same events and digest without them.
  auto twin = SessionEngine::Create("s1", s, CheckedConfig(s));
  ASSERT_TRUE(twin.ok());
  Ok(twin->Join("ana"));
  Ok(twin->Start());
  Ok(twin->Join("ben"));
  EXPECT_NE(digest, 0u);
  const Events plain = Ok(Apply(*twin, Danced(*twin, [](const Genome&) { return false; })));
  EXPECT_EQ(twin->Digest(), engine->Digest());
  EXPECT_EQ(plain.size(), checked.size());
  ASSERT_TRUE(engine->OrderOf("ana") && engine->OrderOf("ben"));
  EXPECT_EQ(engine->OrderOf("ben")->size(), 4u);
}

TEST(RoutineRoundsTest, ARoutineThatFallsIsReplacedNeverShownAndItsMoveLearnedAsAFall) {
  const space::DanceSpace s = ScoredSpace(5);
  auto engine = SessionEngine::Create("s1", s, CheckedConfig(s));
  ASSERT_TRUE(engine.ok());
  Ok(engine->Join("ana"));
  Ok(engine->Start());
  const auto [fallen, routine] = engine->candidates()[1];
  const Events checked = Ok(Apply(*engine, Danced(*engine, [&](const Genome& g) {
    return g == routine;
  })));
  EXPECT_FALSE(Has(checked, "generation.started")) << "its replacement is checked first";
  const auto event = std::find_if(checked.begin(), checked.end(), [](const SessionEvent& e) {
    return e.name == "routines.checked";
  });
  const json data = json::parse(event->data_json);
  ASSERT_EQ(data["fell"].size(), 1u);
  EXPECT_EQ(data["fell"][0]["candidate"], fallen);
  EXPECT_EQ(data["fell"][0]["replaced_by"], "g0c4");
  EXPECT_EQ(data["stood"].size(), 3u);
  ASSERT_EQ(engine->Unchecked().size(), 1u);
  EXPECT_EQ(engine->Unchecked()[0].first, "g0c4");
  EXPECT_EQ(engine->candidates()[1].first, "g0c4") << "in the fallen routine's place";
  // It fell 2.5 s in, on its way (1 s a step) to its third posture: that move is a fall now,
  // Q = 0 + alpha (-fall_penalty - 0).
  EXPECT_DOUBLE_EQ(engine->routine_rounds()->table().Q(routine[1], routine[2]), -0.5);
  Ok(Apply(*engine, Danced(*engine, [](const Genome&) { return false; })));
  const std::vector<std::string> order = *engine->OrderOf("ana");
  EXPECT_EQ(order.size(), 4u);
  EXPECT_EQ(std::count(order.begin(), order.end(), fallen), 0);
  EXPECT_TRUE(engine->Withheld(fallen));
  EXPECT_EQ(*engine->GenomeOf(fallen), routine) << "operators can still look at it";
  EXPECT_EQ(Refused(engine->Score("ana", ScoreFor(fallen, "k1", 5, 5))).code,
            protocol::ErrorCode::kNotFound);
}

TEST(RoutineRoundsTest, OnMusicAFallIsLearnedAsTheMoveBetweenTheSameTwoBeats) {
  // Postures on beats 10, 10.5, 11.5 and 12 s: 0.75 s in is halfway between the second and the
  // third, which is 1.5 s in on a grid of 1 s steps.
  const std::vector<double> beats = {10.0, 10.5, 11.5, 12.0, 12.5};
  EXPECT_DOUBLE_EQ(OnStepGrid(0.0, beats, 4, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(OnStepGrid(0.5, beats, 4, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(OnStepGrid(1.0, beats, 4, 1.0), 1.5);
  EXPECT_DOUBLE_EQ(OnStepGrid(2.25, beats, 4, 1.0), 3.25) << "after the last posture";
  // The same fall (1 s into the dance) on music and on the step grid it maps to (1.5 s).
  const space::DanceSpace s = ScoredSpace(5);
  SessionConfig on_music = CheckedConfig(s);
  on_music.routines.music = "song.wav";
  on_music.routines.beats = beats;
  auto a = SessionEngine::Create("s1", s, on_music);
  ASSERT_TRUE(a.ok()) << a.error().ToString();
  Ok(a->Join("ana"));
  Ok(a->Start());
  const Genome routine = a->candidates()[0].second;
  RoutinesCheckedCommand fall{a->generation(), {}};
  for (const auto& [cid, r] : a->Unchecked())
    fall.checks.push_back(
        {cid, r == routine, r == routine ? 1.0 : 0.0, r == routine ? "tilt" : "", {}, {}});
  Ok(Apply(*a, fall));
  // At 1.5 s on the step grid: on the way to posture ceil(1.5) - 1 = 1, from posture 0.
  EXPECT_DOUBLE_EQ(a->routine_rounds()->table().Q(routine[0], routine[1]), -0.5);
  // The song's name and beats are journaled: replay needs no file.
  auto read = ConfigFromJson(ConfigToJson(on_music));
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  EXPECT_EQ(read->routines.music, "song.wav");
  EXPECT_EQ(read->routines.beats, beats);
  // A song with fewer beats than a routine has postures is refused, naming it.
  on_music.routines.beats = {1.0, 2.0};
  auto few = SessionEngine::Create("s1", s, on_music);
  ASSERT_FALSE(few.ok());
  EXPECT_EQ(few.error().where, "routines.music");
  EXPECT_NE(few.error().message.find("song.wav has 2 beats"), std::string::npos)
      << few.error().message;
}

TEST(RoutineRoundsTest, APlaceWhoseRoutinesFallThreeTimesIsLeftOutAndAllFallingClosesTheSession) {
  const space::DanceSpace s = ScoredSpace(5);
  auto engine = SessionEngine::Create("s1", s, CheckedConfig(s));
  ASSERT_TRUE(engine.ok());
  Ok(engine->Join("ana"));
  Ok(engine->Start());
  // Whatever lands in the first place falls; the others stand.
  for (int round = 0; round < 3; ++round) {
    const std::string first = engine->candidates()[0].first;
    Ok(Apply(*engine, Danced(*engine, [&](const Genome& g) {
      return g == engine->candidates()[0].second;
    })));
    EXPECT_EQ(engine->phase(), Phase::kRunning) << round;
  }
  EXPECT_EQ(engine->candidates().size(), 3u);
  ASSERT_TRUE(engine->OrderOf("ana"));
  EXPECT_EQ(engine->OrderOf("ana")->size(), 3u);

  auto doomed = SessionEngine::Create("s2", s, CheckedConfig(s));
  ASSERT_TRUE(doomed.ok());
  Ok(doomed->Start());
  Events last;
  for (int round = 0; round < 3; ++round)
    last = Ok(Apply(*doomed, Danced(*doomed, [](const Genome&) { return true; })));
  EXPECT_TRUE(Has(last, "session.closed"));
  EXPECT_EQ(doomed->phase(), Phase::kClosed);
}

TEST(RoutineRoundsTest, ChecksThatDoNotFitTheSessionAreRefusedAndTheirJournalTextReadsBack) {
  const space::DanceSpace s = ScoredSpace(5);
  auto engine = SessionEngine::Create("s1", s, CheckedConfig(s));
  ASSERT_TRUE(engine.ok());
  Ok(engine->Start());
  EXPECT_EQ(Refused(engine->RoutinesChecked(3, {})).code, protocol::ErrorCode::kConflict);
  EXPECT_EQ(Refused(engine->RoutinesChecked(0, {{"g9c9", false, 0.0, "", {}, {}}})).field,
            "candidate");
  EXPECT_EQ(Refused(engine->RoutinesChecked(
                        0, {{"g0c0", false, 0.0, "", {}, {}}, {"g0c0", false, 0.0, "", {}, {}}}))
                .code,
            protocol::ErrorCode::kBadRequest);
  EXPECT_EQ(Refused(engine->RoutinesChecked(0, {{"g0c0", true, -1.0, "tilt", {}, {}}})).field,
            "at");
  const std::uint64_t before = engine->Digest();
  EXPECT_EQ(engine->Unchecked().size(), 4u) << "a refusal changes nothing";
  EXPECT_EQ(engine->Digest(), before);
  // A posture session has nothing to check.
  auto posture = SessionEngine::Create("s2", Space(), Config());
  ASSERT_TRUE(posture.ok());
  EXPECT_EQ(Refused(posture->RoutinesChecked(0, {})).code, protocol::ErrorCode::kBadRequest);

  const RoutinesCheckedCommand c{
      0, {{"g0c0", true, 2.25, "contact", {}, {}}, {"g0c1", false, 0.0, "", 0.75, 0.125}}};
  auto read = CommandFromJson(CommandToJson(c));
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  const auto& back = std::get<RoutinesCheckedCommand>(*read);
  EXPECT_EQ(back.generation, 0);
  ASSERT_EQ(back.checks.size(), 2u);
  EXPECT_EQ(back.checks[0].candidate, "g0c0");
  EXPECT_TRUE(back.checks[0].fell);
  EXPECT_EQ(back.checks[0].at, 2.25);
  EXPECT_EQ(back.checks[0].reason, "contact");
  EXPECT_FALSE(back.checks[1].fell);
  // Rhythm figures read back where measured, and a check without them is journaled as before.
  EXPECT_FALSE(back.checks[0].beat_alignment.has_value());
  EXPECT_EQ(back.checks[1].beat_alignment, 0.75);
  EXPECT_EQ(back.checks[1].foot_skating, 0.125);
  EXPECT_EQ(CommandToJson(RoutinesCheckedCommand{0, {{"g0c0", true, 2.25, "contact", {}, {}}}}),
            R"({"checks":[{"at":2.25,"candidate":"g0c0","fell":true,"reason":"contact"}],)"
            R"("generation":0,"op":"routines_checked"})");
  // The setting reads back, and journals from before it existed did not check.
  auto config = ConfigFromJson(ConfigToJson(CheckedConfig(s)));
  ASSERT_TRUE(config.ok());
  EXPECT_TRUE(config->routines.check);
  json old = json::parse(ConfigToJson(RoutineConfig(s)));
  old["routines"].erase("check");
  auto before_checks = ConfigFromJson(old.dump());
  ASSERT_TRUE(before_checks.ok());
  EXPECT_FALSE(before_checks->routines.check);
}

SessionConfig ShownAsCheckedConfig(const space::DanceSpace& s) {
  SessionConfig c = CheckedConfig(s);
  c.routines.show_as_checked = true;
  return c;
}

// One routine's check: it stood, or fell 2.5 s in.
RoutinesCheckedCommand CheckOf(const SessionEngine& engine, std::size_t k, bool fell = false) {
  const std::string cid = engine.Unchecked().at(k).first;
  return {engine.generation(), {{cid, fell, fell ? 2.5 : 0.0, fell ? "tilt" : "", {}, {}}}};
}

const SessionEvent* Find(const Events& events, const std::string& name) {
  const auto it = std::find_if(events.begin(), events.end(),
                               [&](const SessionEvent& e) { return e.name == name; });
  return it == events.end() ? nullptr : &*it;
}

TEST(RoutineRoundsTest, EvaluatorsStartOnTheFirstRoutineThatStandsAndTheRestJoinIt) {
  const space::DanceSpace s = ScoredSpace(5);
  auto engine = SessionEngine::Create("s1", s, ShownAsCheckedConfig(s));
  ASSERT_TRUE(engine.ok()) << engine.error().ToString();
  Ok(engine->Join("ana"));
  Ok(engine->Start());
  EXPECT_FALSE(engine->OrderOf("ana"));
  // The first routine that stands opens the generation, with the three still being danced.
  const std::string first = engine->Unchecked()[0].first;
  const Events opened = Ok(Apply(*engine, CheckOf(*engine, 0)));
  const SessionEvent* started = Find(opened, "generation.started");
  ASSERT_TRUE(started);
  const json data = json::parse(started->data_json);
  ASSERT_EQ(data["candidates"].size(), 1u);
  EXPECT_EQ(data["candidates"][0]["candidate"], first);
  EXPECT_EQ(data["checking"], 3);
  EXPECT_EQ(*engine->OrderOf("ana"), std::vector<std::string>{first});
  EXPECT_FALSE(engine->Withheld(first));
  EXPECT_TRUE(engine->Withheld(engine->Unchecked()[0].first));
  // Scored before the rest are checked: the generation waits for them, not finished.
  Ok(engine->Score("ana", ScoreFor(first, "k1", 5, 5)));
  EXPECT_EQ(engine->history().size(), 0u);
  EXPECT_EQ(Refused(engine->Score("ana", ScoreFor(engine->Unchecked()[0].first, "k2", 5, 5))).code,
            protocol::ErrorCode::kForbidden)
      << "a routine still being danced is given to nobody";
  // Someone joining now is given what has stood.
  EXPECT_TRUE(Has(Ok(engine->Join("ben")), "candidates.assigned"));
  EXPECT_EQ(engine->OrderOf("ben")->size(), 1u);
  // A fall shows nothing new: its replacement is danced in turn.
  const Events fell = Ok(Apply(*engine, CheckOf(*engine, 0, true)));
  EXPECT_FALSE(Has(fell, "generation.grown"));
  EXPECT_EQ(engine->Unchecked().size(), 3u);
  // The next that stands joins the generation, at the end of each evaluator's order.
  const std::string second = engine->Unchecked()[0].first;
  const Events grown = Ok(Apply(*engine, CheckOf(*engine, 0)));
  const SessionEvent* joined = Find(grown, "generation.grown");
  ASSERT_TRUE(joined);
  EXPECT_EQ(json::parse(joined->data_json)["candidates"][0]["candidate"], second);
  EXPECT_EQ(json::parse(joined->data_json)["checking"], 2);
  EXPECT_EQ(*engine->OrderOf("ana"), (std::vector<std::string>{first, second}));
  EXPECT_EQ(std::count_if(grown.begin(), grown.end(),
                          [](const SessionEvent& e) { return e.name == "candidates.assigned"; }),
            2);
  while (!engine->Unchecked().empty()) Ok(Apply(*engine, CheckOf(*engine, 0)));
  EXPECT_EQ(engine->OrderOf("ana")->size(), 4u);
  // The generation completes once both have scored every routine.
  for (const std::string who : {"ana", "ben"}) {
    const std::vector<std::string> order = *engine->OrderOf(who);
    for (const std::string& c : order)
      if (!engine->HasScored(who, c)) Ok(engine->Score(who, ScoreFor(c, who + c, 6, 6)));
  }
  EXPECT_EQ(engine->history().size(), 1u);
  EXPECT_EQ(engine->generation(), 1);
}

TEST(RoutineRoundsTest, APlaceLeftOutLastCompletesAGenerationScoredAlready) {
  const space::DanceSpace s = ScoredSpace(5);
  auto engine = SessionEngine::Create("s1", s, ShownAsCheckedConfig(s));
  ASSERT_TRUE(engine.ok());
  Ok(engine->Join("ana"));
  Ok(engine->Start());
  // Three stand and are scored; the last place falls three times.
  for (int k = 0; k < 3; ++k) Ok(Apply(*engine, CheckOf(*engine, 0)));
  const std::vector<std::string> order = *engine->OrderOf("ana");
  for (const std::string& c : order) Ok(engine->Score("ana", ScoreFor(c, c, 6, 6)));
  EXPECT_EQ(engine->history().size(), 0u);
  Ok(Apply(*engine, CheckOf(*engine, 0, true)));
  Ok(Apply(*engine, CheckOf(*engine, 0, true)));
  const Events last = Ok(Apply(*engine, CheckOf(*engine, 0, true)));
  EXPECT_TRUE(Has(last, "generation.completed"));
  EXPECT_EQ(engine->history().at(0).size(), 3u);
}

TEST(RoutineRoundsTest, ShowingAsCheckedChangesNothingOutsideACheckedRoutineSession) {
  // The setting is journaled with routines only: a posture session must run as it replays.
  SessionConfig c = Config();
  auto plain = SessionEngine::Create("s1", Space(), c);
  c.routines.show_as_checked = true;
  auto flagged = SessionEngine::Create("s1", Space(), c);
  ASSERT_TRUE(plain.ok() && flagged.ok());
  for (SessionEngine* e : {&*plain, &*flagged}) {
    Ok(e->Join("ana"));
    Ok(e->Start());
  }
  EXPECT_EQ(plain->Digest(), flagged->Digest());
}

TEST(RoutineRoundsTest, RoutinesShownAsCheckedReplayFromTheJournalAndOldSessionsWaitForAll) {
  const space::DanceSpace s = ScoredSpace(5);
  // The order of the checks decides: the same commands give the same digests.
  std::vector<std::uint64_t> digests[2];
  for (auto& d : digests) {
    auto engine = SessionEngine::Create("s1", s, ShownAsCheckedConfig(s));
    ASSERT_TRUE(engine.ok());
    Ok(engine->Join("ana"));
    Ok(engine->Start());
    for (std::size_t k : {2u, 0u, 1u}) {
      Ok(Apply(*engine, CheckOf(*engine, std::min(k, engine->Unchecked().size() - 1), k == 0)));
      d.push_back(engine->Digest());
    }
  }
  EXPECT_EQ(digests[0], digests[1]);
  // The setting is journaled; a journal without it (written before) shows a round whole.
  auto config = ConfigFromJson(ConfigToJson(ShownAsCheckedConfig(s)));
  ASSERT_TRUE(config.ok());
  EXPECT_TRUE(config->routines.show_as_checked);
  json old = json::parse(ConfigToJson(ShownAsCheckedConfig(s)));
  old["routines"].erase("show_as_checked");
  auto before = ConfigFromJson(old.dump());
  ASSERT_TRUE(before.ok());
  EXPECT_FALSE(before->routines.show_as_checked);
  auto engine = SessionEngine::Create("s1", s, *before);
  ASSERT_TRUE(engine.ok());
  Ok(engine->Join("ana"));
  Ok(engine->Start());
  EXPECT_FALSE(Has(Ok(Apply(*engine, CheckOf(*engine, 0))), "generation.started"));
  EXPECT_FALSE(engine->OrderOf("ana"));
}

}  // namespace
}  // namespace odori::session
