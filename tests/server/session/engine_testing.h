#pragma once
// What the session engine's tests share: a learned and imagined bundled space, a small
// configuration, and helpers that unwrap a command's outcome.
#include <gtest/gtest.h>

#include <string>
#include <variant>
#include <vector>

#include "server/session/session_engine.h"
#include "server/space/imagination.h"
#include "tests/server/space/test_space.h"

namespace odori::session::testing {

using Events = std::vector<SessionEvent>;

inline const space::DanceSpace& Space() {
  static const space::DanceSpace space = [] {
    space::DanceSpace s = space::testing::LearnedBundledSpace();
    space::Imagine(&s, &space::testing::BundledCase().robot.couplings, {});
    return s;
  }();
  return space;
}

inline SessionConfig Config(std::uint64_t seed = 7) {
  SessionConfig c;
  c.limbs = {0, 1};
  c.population = 6;
  c.generations = 3;
  c.seed = seed;
  c.base = Space().postures().front().id;
  return c;
}

inline Events Ok(std::variant<Events, Refusal> r) {
  if (auto* refusal = std::get_if<Refusal>(&r)) ADD_FAILURE() << refusal->message;
  return std::get<Events>(std::move(r));
}

inline Refusal Refused(std::variant<Events, Refusal> r) {
  EXPECT_TRUE(std::holds_alternative<Refusal>(r)) << "the command was carried out";
  return std::holds_alternative<Refusal>(r) ? std::get<Refusal>(r) : Refusal{};
}

inline protocol::ScoreSubmit ScoreFor(const std::string& candidate, const std::string& score_id,
                               int retention, int innovation) {
  protocol::ScoreSubmit s;
  s.id = "r-" + score_id;
  s.session = "s1";
  s.candidate = candidate;
  s.score_id = score_id;
  s.scores = {{"basic feature retention", retention}, {"innovation", innovation}};
  return s;
}

}  // namespace odori::session::testing
