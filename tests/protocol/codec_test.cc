#include "protocol/codec.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "tests/protocol/samples.h"

namespace odori::protocol {
namespace {

using nlohmann::json;

const ClientMessage& Parsed(const std::variant<ClientMessage, Rejection>& r) {
  if (auto* rej = std::get_if<Rejection>(&r)) ADD_FAILURE() << rej->message;
  return std::get<ClientMessage>(r);
}

TEST(CodecTest, EveryClientMessageSurvivesARoundTrip) {
  for (const ClientMessage& m : testing::ClientSamples()) {
    const std::string text = Serialize(m);
    const auto back = ParseClientMessage(text);
    ASSERT_TRUE(std::holds_alternative<ClientMessage>(back)) << text;
    const ClientMessage& p = Parsed(back);
    EXPECT_EQ(TypeName(p), TypeName(m));
    EXPECT_EQ(RequestId(p), RequestId(m));
    EXPECT_EQ(Serialize(p), text);  // every field came back
  }
  const auto create = ParseClientMessage(Serialize(testing::ClientSamples()[1]));
  const auto& c = std::get<SessionCreate>(Parsed(create));
  EXPECT_EQ(c.seed, 18446744073709551615ull);
  ASSERT_EQ(c.criteria.size(), 2u);
  EXPECT_EQ(c.criteria[1].name, "innovation");
  const auto score = ParseClientMessage(Serialize(testing::ClientSamples()[7]));
  const auto& s = std::get<ScoreSubmit>(Parsed(score));
  ASSERT_EQ(s.scores.size(), 2u);
  EXPECT_EQ(s.comment, "graceful arms");
}

TEST(CodecTest, CriteriaDefaultToOneToTen) {
  const auto r = ParseClientMessage(
      R"({"type":"session.create","id":"a","space":"s","limbs":["L1"],"population":4,)"
      R"("generations":2,"seed":1,"criteria":[{"name":"innovation"}]})");
  const auto& c = std::get<SessionCreate>(Parsed(r));
  EXPECT_EQ(c.criteria[0].min, 1);
  EXPECT_EQ(c.criteria[0].max, 10);
  EXPECT_EQ(c.panel, 0);
}

// JSON (and the schemas' "integer") does not tell 7 from 7.0: neither does the codec; 7.5 and
// numbers past 64 bits are still refused, naming the field.
TEST(CodecTest, AWholeNumberWrittenWithAFractionIsThatInteger) {
  const auto score = ParseClientMessage(
      R"({"type":"score.submit","id":"a","session":"s1","candidate":"g0c1","score_id":"k",)"
      R"("scores":{"innovation":7.0,"basic feature retention":1e1}})");
  const auto& s = std::get<ScoreSubmit>(Parsed(score));
  EXPECT_EQ(s.scores, (std::vector<std::pair<std::string, int>>{{"basic feature retention", 10},
                                                                {"innovation", 7}}));
  const auto create = ParseClientMessage(
      R"({"type":"session.create","id":"a","space":"s","limbs":["L1"],"population":4.0,)"
      R"("generations":2,"seed":1e3})");
  const auto& c = std::get<SessionCreate>(Parsed(create));
  EXPECT_EQ(c.population, 4);
  EXPECT_EQ(c.seed, 1000u);
  const std::string score_of = R"({"type":"score.submit","id":"a","session":"s1",)"
                               R"("candidate":"c","score_id":"k","scores":{"innovation":)";
  const std::string resume_after =
      R"({"type":"events.resume","id":"a","session":"s1","after_seq":)";
  const std::vector<std::string> refused = {score_of + "7.5}}", score_of + "-0.5}}",
                                            resume_after + "1e19}", resume_after + "true}"};
  for (const std::string& frame : refused) {
    const auto r = ParseClientMessage(frame);
    ASSERT_TRUE(std::holds_alternative<Rejection>(r)) << frame;
    EXPECT_EQ(std::get<Rejection>(r).code, ErrorCode::kBadRequest) << frame;
    EXPECT_FALSE(std::get<Rejection>(r).field.empty()) << frame;
  }
}

// A revision names the score it replaces; written back, the field is there only when set.
TEST(CodecTest, AScoreMayReviseAnother) {
  const auto r = ParseClientMessage(
      R"({"type":"score.submit","id":"a","session":"s1","candidate":"g0c1","score_id":"k2",)"
      R"("revises":"k1","scores":{"innovation":7}})");
  const auto& s = std::get<ScoreSubmit>(Parsed(r));
  EXPECT_EQ(s.revises, "k1");
  EXPECT_NE(Serialize(ClientMessage{s}).find(R"("revises":"k1")"), std::string::npos);
  ScoreSubmit first = s;
  first.revises.clear();
  EXPECT_EQ(Serialize(ClientMessage{first}).find("revises"), std::string::npos);
}

TEST(CodecTest, CriteriaCarryTheirDescriptions) {
  const std::string head =
      R"({"type":"session.create","id":"a","space":"s","limbs":["L1"],"population":4,)"
      R"("generations":2,"seed":1,"criteria":[{"name":"flow","description":")";
  const auto r = ParseClientMessage(head + R"(how one shape leads to the next"}]})");
  const auto& c = std::get<SessionCreate>(Parsed(r));
  EXPECT_EQ(c.criteria[0].description, "how one shape leads to the next");
  EXPECT_NE(Serialize(ClientMessage{c}).find(R"("description":"how one shape leads to the next")"),
            std::string::npos);
  const auto long_one = ParseClientMessage(head + std::string(501, 'x') + R"("}]})");
  ASSERT_TRUE(std::holds_alternative<Rejection>(long_one));
  EXPECT_EQ(std::get<Rejection>(long_one).field, "criteria[0].description");
}

// The same table the schema test reads: each malformed frame, its code and the field named.
TEST(CodecTest, MalformedFramesGetTheirTypedErrors) {
  std::ifstream in(std::string(ODORI_TEST_SOURCE_DIR) + "/protocol/malformed.json");
  ASSERT_TRUE(in) << "malformed.json";
  const json table = json::parse(in);
  ASSERT_GE(table.size(), 25u);
  for (const json& row : table) {
    const std::string label = row["label"];
    const auto r = ParseClientMessage(row["frame"].get<std::string>());
    ASSERT_TRUE(std::holds_alternative<Rejection>(r)) << label;
    const Rejection& rej = std::get<Rejection>(r);
    EXPECT_EQ(ErrorCodeName(rej.code), row["code"].get<std::string>()) << label;
    EXPECT_EQ(rej.field, row["field"].get<std::string>()) << label << ": " << rej.message;
    EXPECT_FALSE(rej.message.empty()) << label;
    if (!rej.field.empty()) {
      EXPECT_NE(rej.message.find(rej.field), std::string::npos) << label;
    }
  }
}

TEST(CodecTest, ErrorsRepeatTheRequestIdWhenItCanBeRead) {
  auto r = ParseClientMessage(R"({"type":"session.get","id":"q-7","session":""})");
  ASSERT_TRUE(std::holds_alternative<Rejection>(r));
  EXPECT_EQ(std::get<Rejection>(r).id, "q-7");
  EXPECT_EQ(std::get<Rejection>(r).field, "session");
  r = ParseClientMessage(R"({"type":"session.get","id":"bad id","session":"s"})");
  EXPECT_EQ(std::get<Rejection>(r).id, "");
  const json reply = json::parse(Serialize(ToErrorReply(std::get<Rejection>(r))));
  EXPECT_TRUE(reply["id"].is_null());
  EXPECT_EQ(reply["code"], "bad_request");
  EXPECT_EQ(reply["field"], "id");
}

TEST(CodecTest, ServerMessagesSerialise) {
  Welcome w;
  w.id = "r1";
  w.role = "evaluator";
  w.server = "odori 0.1.0";
  w.session = "s1";
  w.evaluator = "e7";
  json j = json::parse(Serialize(w));
  EXPECT_EQ(j["type"], "welcome");
  EXPECT_EQ(j["evaluator"], "e7");  // an evaluator learns its own id
  EXPECT_FALSE(
      json::parse(Serialize(Welcome{"r1", "operator", "odori", "", "", {}})).contains("evaluator"));
  EXPECT_EQ(j["protocol"], kProtocolVersion);
  EXPECT_EQ(j["limits"]["max_frame_bytes"], 65536);
  j = json::parse(Serialize(Result{"r2", R"({"session":"s1"})"}));
  EXPECT_EQ(j["result"]["session"], "s1");
  j = json::parse(Serialize(Event{"s1", 42, "generation.started", R"({"generation":3})"}));
  EXPECT_EQ(j["seq"], 42);
  EXPECT_EQ(j["data"]["generation"], 3);
  j = json::parse(Serialize(ErrorReply{"r3", ErrorCode::kRateLimited, "slow down", ""}));
  EXPECT_EQ(j["code"], "rate_limited");
  EXPECT_FALSE(j.contains("field"));
}

// Random damage to valid frames: the codec answers every one, message or rejection, and never
// throws or crashes (the sanitizer build watches).
TEST(CodecTest, DamagedFramesNeverBreakTheCodec) {
  std::mt19937_64 rng(11);
  std::vector<std::string> seeds;
  for (const ClientMessage& m : testing::ClientSamples()) seeds.push_back(Serialize(m));
  const std::string alphabet = "{}[]\",:0123456789-+.eE tfnul\\\x01\xff";
  int rejected = 0;
  for (int n = 0; n < 20000; ++n) {
    std::string frame = seeds[rng() % seeds.size()];
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits && !frame.empty(); ++e) {
      const std::size_t at = rng() % frame.size();
      switch (rng() % 3) {
        case 0:
          frame[at] = alphabet[rng() % alphabet.size()];
          break;
        case 1:
          frame.erase(at, 1 + rng() % 8);
          break;
        default:
          frame.insert(at, 1, alphabet[rng() % alphabet.size()]);
          break;
      }
    }
    const auto r = ParseClientMessage(frame);
    if (std::holds_alternative<Rejection>(r)) {
      ++rejected;
      EXPECT_FALSE(std::get<Rejection>(r).message.empty());
    }
  }
  EXPECT_GT(rejected, 10000);
}

}  // namespace
}  // namespace odori::protocol
