// Routine sessions: people score routines composed by Softmax over Sarsa values, and their
// scores become the rewards the next round is composed from.
#include "server/session/routine_rounds.h"

#include <gtest/gtest.h>

#include <algorithm>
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

}  // namespace
}  // namespace odori::session
