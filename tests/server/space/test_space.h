#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "server/space/dance_space.h"
#include "server/space/demonstration.h"
#include "server/space/learning.h"
#include "server/space/space_config.h"

namespace odori::space::testing {

inline std::string DataPath(const std::string& rel) {
  return std::string(ODORI_TEST_DATA_DIR) + "/" + rel;
}

/// The bundled paper case: definition and robot.
struct Bundled {
  SpaceDefinition definition;
  RobotContext robot;
};

inline const Bundled& BundledCase() {
  static const Bundled b = [] {
    auto def = LoadSpaceConfig(DataPath("spaces/nao_tibetan_tap.json"));
    if (!def.ok()) ADD_FAILURE() << def.error().ToString();
    auto robot = LoadRobotContext(def->definition.robot);
    if (!robot.ok()) ADD_FAILURE() << robot.error().ToString();
    return Bundled{def->definition, std::move(*robot)};
  }();
  return b;
}

/// The bundled space with both bundled demonstrations learned.
inline DanceSpace LearnedBundledSpace() {
  const Bundled& b = BundledCase();
  DanceSpace space(b.definition);
  auto learned = LearnFiles(&space, b.robot.model,
                            {DataPath("demos/tibetan_tap/tap_phrase_a.json"),
                             DataPath("demos/tibetan_tap/tap_phrase_b.motion")});
  EXPECT_TRUE(learned.ok()) << learned.error().ToString();
  return space;
}

/// A one-limb space over joints with the given degree domains, d = neighborhood.
inline SpaceDefinition SmallDefinition(std::vector<std::pair<double, double>> domains,
                                       double neighborhood, std::int64_t capacity = 1'000'000) {
  SpaceDefinition def;
  def.name = "small";
  def.robot.name = "none";
  Limb limb{"L1", "test limb", {}, Constraint::kFree, neighborhood, capacity};
  for (std::size_t i = 0; i < domains.size(); ++i) {
    def.joints.push_back(
        {"J" + std::to_string(i + 1), domains[i].first, domains[i].second, Unit::kDegree});
    limb.joints.push_back(static_cast<int>(i));
  }
  def.limbs.push_back(limb);
  return def;
}

/// Values of every element of a limb, in order.
inline std::vector<std::vector<double>> AllValues(const DanceSpace& s, int limb) {
  std::vector<std::vector<double>> out;
  const ElementTable& t = s.elements(limb);
  for (std::size_t r = 0; r < t.size(); ++r)
    out.emplace_back(t.values(r).begin(), t.values(r).end());
  return out;
}

/// Asserts two spaces hold the same elements (with provenance), postures and routines.
inline void ExpectSameSpace(const DanceSpace& a, const DanceSpace& b) {
  ASSERT_EQ(a.name(), b.name());
  ASSERT_EQ(a.joints().size(), b.joints().size());
  for (std::size_t l = 0; l < a.limbs().size(); ++l) {
    const ElementTable &ta = a.elements(static_cast<int>(l)), &tb = b.elements(static_cast<int>(l));
    ASSERT_EQ(ta.size(), tb.size()) << "limb " << l;
    for (std::size_t r = 0; r < ta.size(); ++r) {
      const DanceElement ea = ta.Get(r), eb = tb.Get(r);
      EXPECT_EQ(ea.id, eb.id);
      EXPECT_EQ(ea.values, eb.values);
      EXPECT_EQ(ea.origin, eb.origin);
      EXPECT_EQ(ea.parent, eb.parent);
      EXPECT_EQ(ea.changes, eb.changes);
      EXPECT_EQ(ea.demonstration, eb.demonstration);
      EXPECT_EQ(ea.pose, eb.pose);
    }
  }
  ASSERT_EQ(a.postures().size(), b.postures().size());
  for (std::size_t p = 0; p < a.postures().size(); ++p) {
    EXPECT_EQ(a.postures()[p].elements, b.postures()[p].elements);
    EXPECT_EQ(a.postures()[p].name, b.postures()[p].name);
    EXPECT_EQ(a.postures()[p].aesthetic, b.postures()[p].aesthetic);
  }
  ASSERT_EQ(a.routines().size(), b.routines().size());
  for (std::size_t r = 0; r < a.routines().size(); ++r) {
    ASSERT_EQ(a.routines()[r].steps.size(), b.routines()[r].steps.size());
    for (std::size_t s = 0; s < a.routines()[r].steps.size(); ++s) {
      EXPECT_EQ(a.routines()[r].steps[s].posture, b.routines()[r].steps[s].posture);
      EXPECT_EQ(a.routines()[r].steps[s].time, b.routines()[r].steps[s].time);
    }
  }
  ASSERT_EQ(a.demonstrations().size(), b.demonstrations().size());
  for (std::size_t d = 0; d < a.demonstrations().size(); ++d) {
    const DemonstrationRecord &da = a.demonstrations()[d], &db = b.demonstrations()[d];
    EXPECT_EQ(da.id, db.id);
    EXPECT_EQ(da.name, db.name);
    EXPECT_EQ(da.format, db.format);
    EXPECT_EQ(da.source, db.source);
    EXPECT_EQ(da.content_hash, db.content_hash);
    EXPECT_EQ(da.pose_names, db.pose_names);
    EXPECT_EQ(da.adjustments, db.adjustments) << da.name;
  }
  EXPECT_EQ(a.definition().robot.urdf, b.definition().robot.urdf);
  EXPECT_EQ(a.next_id(), b.next_id());
}

/// The bundled space with, besides its two demonstrations, one whose reading clamped values
/// (HeadYaw twice, LHand once), skipped Pepper's HipPitch and left a note.
inline DanceSpace SpaceWithProvenance() {
  const Bundled& b = BundledCase();
  DanceSpace space = LearnedBundledSpace();
  auto demo = ParseWebotsMotion(
      "#WEBOTS_MOTION,V1.0,HeadYaw,HeadPitch,HipPitch,LPhalanx1\n"
      "00:00:000,A,2.5,0.1,0.3,1.5\n00:00:500,B,-2.6,0.2,0.3,0.5\n",
      "clamped.motion", b.robot.model, b.definition);
  EXPECT_TRUE(demo.ok()) << demo.error().ToString();
  demo->adjustments.notes.push_back("a note kept with the demonstration");
  EXPECT_EQ(demo->adjustments.clamped.size(), 2u);
  EXPECT_TRUE(Learn(&space, b.robot.model, *demo).ok());
  return space;
}

/// A scratch folder removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("odori-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter_++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const {
    return path_ / name;
  }

 private:
  static inline int counter_ = 0;
  std::filesystem::path path_;
};

}  // namespace odori::space::testing
