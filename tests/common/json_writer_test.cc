#include "common/json_writer.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

namespace odori {
namespace {

using nlohmann::json;

// Every byte from 1 to 127 and some UTF-8, so that each escape nlohmann makes is compared.
std::string AwkwardText() {
  std::string s;
  for (int c = 1; c < 128; ++c) s += static_cast<char>(c);
  return s + "\xc3\xa9 \xe2\x80\x94 \xf0\x9f\x92\x83";
}

TEST(JsonWriterTest, WritesWhatNlohmannDumpsForTheSameTree) {
  const std::string awkward = AwkwardText();
  JsonWriter w;
  w.BeginObject()
      .Key("a")
      .String(awkward)
      .Key("b")
      .Int(-9007199254740993)
      .Key("c")
      .BeginArray()
      .BeginArray()
      .String("x")
      .Int(7)
      .EndArray()
      .BeginArray()
      .EndArray()
      .Bool(false)
      .EndArray()
      .Key("d")
      .BeginObject()
      .EndObject()
      .Key("e\n\"")
      .Bool(true)
      .EndObject();
  const json tree{{"e\n\"", true},
                  {"d", json::object()},
                  {"c", json::array({json::array({"x", 7}), json::array(), false})},
                  {"b", -9007199254740993},
                  {"a", awkward}};
  const std::string text = w.Take();
  EXPECT_EQ(text, tree.dump());
  EXPECT_EQ(json::parse(text), tree);
}

TEST(JsonWriterTest, StartsEmptyAgainAfterTake) {
  JsonWriter w;
  EXPECT_EQ(w.BeginArray().Int(1).EndArray().Take(), "[1]");
  EXPECT_EQ(w.BeginArray().EndArray().Take(), "[]");
}

}  // namespace
}  // namespace odori
