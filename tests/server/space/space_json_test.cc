#include "server/space/space_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "server/space/imagination.h"
#include "tests/server/space/test_space.h"

namespace odori::space {
namespace {

using ::testing::HasSubstr;

TEST(SpaceJsonTest, ExportImportRoundTrip) {
  DanceSpace s = testing::LearnedBundledSpace();
  Imagine(&s, &testing::BundledCase().robot.couplings, {});
  std::ostringstream out;
  WriteSpaceJson(s, out);
  auto back = ReadSpaceJson(out.str(), "space.json");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  testing::ExpectSameSpace(s, *back);
}

TEST(SpaceJsonTest, ProvenanceOfDemonstrationsRoundTrips) {
  DanceSpace s = testing::SpaceWithProvenance();
  std::ostringstream out;
  WriteSpaceJson(s, out);
  const nlohmann::json doc = nlohmann::json::parse(out.str());
  const nlohmann::json& demo = doc["demonstrations"][2];
  EXPECT_EQ(demo["clamped"][0]["joint"], "HeadYaw");
  EXPECT_EQ(demo["clamped"][0]["clamped"], 2);
  EXPECT_EQ(demo["clamped"][1]["unit"], "percent");
  EXPECT_EQ(demo["skipped_joints"], nlohmann::json::array({"HipPitch"}));
  auto back = ReadSpaceJson(out.str(), "space.json");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  testing::ExpectSameSpace(s, *back);
  ASSERT_EQ(back->demonstrations()[2].adjustments.clamped.size(), 2u);
}

// Exports written before demonstrations carried provenance still import.
TEST(SpaceJsonTest, OlderExportsWithoutProvenanceImport) {
  DanceSpace s = testing::SpaceWithProvenance();
  std::ostringstream out;
  WriteSpaceJson(s, out);
  nlohmann::json doc = nlohmann::json::parse(out.str());
  for (auto& d : doc["demonstrations"])
    for (const char* key : {"clamped", "skipped_joints", "notes"}) d.erase(key);
  auto back = ReadSpaceJson(doc.dump(), "old.json");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  ASSERT_EQ(back->demonstrations().size(), 3u);
  EXPECT_TRUE(back->demonstrations()[2].adjustments.empty());
  EXPECT_EQ(back->elements(1).size(), s.elements(1).size());
}

TEST(SpaceJsonTest, BadDocumentsNameTheField) {
  DanceSpace s = testing::LearnedBundledSpace();
  std::ostringstream out;
  WriteSpaceJson(s, out);
  const nlohmann::json good = nlohmann::json::parse(out.str());
  struct Case {
    const char* label;
    std::function<void(nlohmann::json&)> spoil;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"format", [](auto& j) { j["format"] = "x"; }, "format"},
      {"value outside", [](auto& j) { j["elements"][0]["values"][0] = 500.0; },
       "elements[0].values[0] (HeadYaw)"},
      {"value count", [](auto& j) { j["elements"][0]["values"].erase(0); }, "elements[0].values"},
      {"duplicate id", [](auto& j) { j["elements"][1]["id"] = j["elements"][0]["id"]; },
       "elements[1].id"},
      {"unknown limb", [](auto& j) { j["elements"][0]["limb"] = "L9"; }, "elements[0].limb"},
      {"posture element", [](auto& j) { j["postures"][0]["elements"][1] = 999999; },
       "postures[0].elements[1]"},
      {"routine time", [](auto& j) { j["routines"][0]["steps"][1]["time"] = -1.0; },
       "routines[0].steps[1].time"},
      {"neighborhood", [](auto& j) { j["limbs"][0]["neighborhood"] = 1000; }, "neighborhood"},
      {"origin", [](auto& j) { j["elements"][0]["origin"] = "dreamt"; }, "elements[0].origin"},
      {"clamp unit",
       [](auto& j) {
         j["demonstrations"][0]["clamped"] = R"([{"joint":"HeadYaw","unit":"rad","clamped":1,
                                                  "values":2,"largest_excess":1}])"_json;
       },
       "demonstrations[0].clamped[0].unit"},
      {"clamp counts",
       [](auto& j) {
         j["demonstrations"][0]["clamped"] = R"([{"joint":"HeadYaw","unit":"deg","clamped":3,
                                                  "values":2,"largest_excess":1}])"_json;
       },
       "demonstrations[0].clamped[0]"},
      {"notes",
       [](auto& j) {
         j["demonstrations"][0]["notes"] = {1, 2};
       },
       "demonstrations[0].notes"},
  };
  for (const Case& c : cases) {
    nlohmann::json doc = good;
    c.spoil(doc);
    auto r = ReadSpaceJson(doc.dump(), "space.json");
    ASSERT_FALSE(r.ok()) << c.label;
    EXPECT_THAT(r.error().ToString(), HasSubstr(c.expected)) << c.label;
  }
  EXPECT_FALSE(ReadSpaceJson("not json", "space.json").ok());
}

}  // namespace
}  // namespace odori::space
