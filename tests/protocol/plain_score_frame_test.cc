#include "protocol/plain_score_frame.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "protocol/codec.h"

namespace odori::protocol {
namespace {

// The message the general reader makes of a frame, as text; "" when it refuses it.
std::string ThroughTree(const std::string& frame) {
  auto r = ParseClientMessageThroughTree(frame);
  if (auto* m = std::get_if<ClientMessage>(&r)) return Serialize(*m);
  return "";
}

// What a reader answers: the message or the error, as text.
std::string Answer(const std::variant<ClientMessage, Rejection>& r) {
  if (auto* m = std::get_if<ClientMessage>(&r)) return Serialize(*m);
  return Serialize(ToErrorReply(std::get<Rejection>(r)));
}

// What the plain reader made of it, as the same text; "" when it left it to the general one.
std::string Plain(const std::string& frame) {
  auto m = ReadPlainScoreSubmit(frame);
  return m ? Serialize(ClientMessage{*m}) : "";
}

const std::string kFrame =
    R"({"type":"score.submit","id":"q1","session":"s-1","candidate":"g0c3","score_id":"e1-3",)"
    R"("scores":{"innovation":7,"basic feature retention":10},"comment":"nice arms"})";

TEST(PlainScoreFrameTest, ReadsThePlainShapeAsTheGeneralReaderDoes) {
  const std::vector<std::string> frames = {
      kFrame,
      // Other field order, spaces everywhere JSON allows them, no comment, 0 and 100.
      " {\r\n\t\"scores\" : { \"b\" : 0 , \"a\" : 100 } , \"score_id\":\"x\",\"candidate\":\"c\","
      "\"session\":\"s\",\"id\":\"i\",\"type\":\"score.submit\" }\n",
      R"({"type":"score.submit","id":"a.b:c_d-e","session":"s","candidate":"c","score_id":"k",)"
      R"("scores":{"one":1},"comment":""})",
  };
  for (const std::string& f : frames) {
    ASSERT_NE(Plain(f), "") << f;
    EXPECT_EQ(Plain(f), ThroughTree(f)) << f;
  }
  const auto m = ReadPlainScoreSubmit(kFrame);
  ASSERT_TRUE(m);
  // Criteria come in the order of a JSON object's keys, as the general reader gives them.
  EXPECT_EQ(m->scores, (std::vector<std::pair<std::string, int>>{{"basic feature retention", 10},
                                                                  {"innovation", 7}}));
  EXPECT_EQ(m->comment, "nice arms");
}

TEST(PlainScoreFrameTest, LeavesEverythingElseToTheGeneralReader) {
  auto with = [](const std::string& from, const std::string& to) {
    std::string f = kFrame;
    const auto at = f.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return f.replace(at, from.size(), to);
  };
  const std::vector<std::string> frames = {
      with("nice arms", "caf\xc3\xa9"),                     // not ASCII
      with("nice arms", "nice \\\"arms\\\""),               // an escape
      with("\"q1\"", "\"q\\u0031\""),                       // an escaped id
      with(":7", ":101"),                                   // out of range
      with(":7", ":-1"), with(":7", ":7.0"), with(":7", ":7e0"), with(":7", ":07"),
      with(":7", ":\"7\""),                                 // a string score
      with("\"innovation\"", "\"basic feature retention\""),  // a criterion twice
      with("\"scores\":{\"innovation\":7,\"basic feature retention\":10}", "\"scores\":{}"),
      with("\"scores\":{\"innovation\":7,",
           "\"scores\":{\"a\":1,\"b\":1,\"c\":1,\"d\":1,\"e\":1,\"f\":1,\"g\":1,\"h\":1,"),
      with("\"comment\":\"nice arms\"", "\"comment\":\"" + std::string(2001, 'x') + "\""),
      with("\"comment\"", "\"mood\""),                      // not a field of score.submit
      with("\"id\":\"q1\",", "\"id\":\"q1\",\"id\":\"q2\","),  // a field twice
      with("\"session\":\"s-1\",", ""),                     // a field missing
      with("score.submit", "session.get"),                  // another type
      with("\"s-1\"", "\"s 1\""),                           // not an identifier
      with("\"e1-3\"", "\"" + std::string(65, 'k') + "\""),  // too long
      with("\"g0c3\"", "\"\""),                             // empty
      kFrame + "x", kFrame + "{}",                          // more after the object
      "\xef\xbb\xbf" + kFrame,                              // a byte order mark
      "[" + kFrame + "]", "", "{", kFrame.substr(0, kFrame.size() - 1),
  };
  for (const std::string& f : frames) {
    EXPECT_FALSE(ReadPlainScoreSubmit(f)) << f;
    // And the server's reader answers them as it always did (some are good messages).
    EXPECT_EQ(Answer(ParseClientMessage(f)), Answer(ParseClientMessageThroughTree(f))) << f;
  }
}

TEST(PlainScoreFrameTest, AnyDamagedFrameItAcceptsReadsAsTheGeneralReaderReadsIt) {
  std::mt19937 random(7);
  const std::string alphabet = "{}[]:,\" \\0123456789-.eE+abcinorstuvy_\t\n\x7f\xc3";
  int accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string f = kFrame;
    const int edits = 1 + static_cast<int>(random() % 3);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = random() % (f.size() + 1);
      const char c = alphabet[random() % alphabet.size()];
      switch (random() % 3) {
        case 0: f.insert(at, 1, c); break;
        case 1: if (at < f.size()) f.erase(at, 1); break;
        default: if (at < f.size()) f[at] = c;
      }
    }
    ASSERT_EQ(Answer(ParseClientMessage(f)), Answer(ParseClientMessageThroughTree(f))) << f;
    if (!Plain(f).empty()) ++accepted;
  }
  EXPECT_GT(accepted, 1000);  // the damage leaves many frames plain, so the check bites
}

}  // namespace
}  // namespace odori::protocol
