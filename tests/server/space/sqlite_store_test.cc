#include "server/space/sqlite_store.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>
#include <sstream>

#include "server/space/imagination.h"
#include "tests/server/space/test_space.h"

namespace odori::space {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

std::string Bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::unique_ptr<SpaceStore> Open(const std::filesystem::path& p) {
  auto store = OpenSqliteStore(p);
  EXPECT_TRUE(store.ok()) << store.error().ToString();
  return std::move(*store);
}

void MakeRawDatabase(const std::filesystem::path& p, const char* sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(p.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
}

TEST(SqliteStoreTest, SpaceRoundTripsWithProvenance) {
  TempDir dir;
  DanceSpace s = testing::LearnedBundledSpace();
  Imagine(&s, &testing::BundledCase().robot.couplings, {});
  {
    auto store = Open(dir / "space.sqlite");
    auto saved = store->CreateSpace(s);
    ASSERT_TRUE(saved.ok()) << saved.error().ToString();
    EXPECT_EQ(saved->elements, 5 + 7 + 5 + 535 + 6662);
    EXPECT_EQ(saved->postures, 7);
    EXPECT_EQ(saved->routines, 2);
  }
  auto store = Open(dir / "space.sqlite");
  auto names = store->ListSpaces();
  ASSERT_TRUE(names.ok());
  EXPECT_EQ(*names, std::vector<std::string>{"nao-tibetan-tap"});
  auto back = store->LoadSpace("nao-tibetan-tap");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  testing::ExpectSameSpace(s, *back);
}

TEST(SqliteStoreTest, ProvenanceOfDemonstrationsSurvivesTheStore) {
  TempDir dir;
  DanceSpace s = testing::SpaceWithProvenance();
  {
    auto store = Open(dir / "space.sqlite");
    ASSERT_TRUE(store->CreateSpace(testing::LearnedBundledSpace()).ok());
    auto saved = store->Save(s);  // the clamped demonstration arrives in a later save
    ASSERT_TRUE(saved.ok()) << saved.error().ToString();
    EXPECT_EQ(saved->demonstrations, 1);
  }
  auto back = Open(dir / "space.sqlite")->LoadSpace(s.name());
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  testing::ExpectSameSpace(s, *back);
  const DemonstrationAdjustments& a = back->demonstrations()[2].adjustments;
  ASSERT_EQ(a.clamped.size(), 2u);
  EXPECT_EQ(a.clamped[1].joint, "LHand");
  EXPECT_EQ(a.clamped[1].unit, Unit::kPercent);
  EXPECT_EQ(a.skipped_joints, std::vector<std::string>{"HipPitch"});
  EXPECT_EQ(a.notes.size(), 1u);
}

// A database of schema version 4 (before demonstrations kept provenance: migration 5 only adds
// a table and two columns, so removing them gives the older file) opens, reads with no
// provenance, and stores new demonstrations with theirs.
TEST(SqliteStoreTest, AVersion4DatabaseOpensAndKeepsNewProvenance) {
  TempDir dir;
  const auto path = dir / "old.sqlite";
  {
    auto store = Open(path);
    ASSERT_TRUE(store->CreateSpace(testing::LearnedBundledSpace()).ok());
  }
  MakeRawDatabase(path,
                  "DROP TABLE demonstration_clamp; ALTER TABLE demonstration DROP COLUMN notes; "
                  "ALTER TABLE demonstration DROP COLUMN skipped_joints; PRAGMA user_version = 4;");
  auto store = Open(path);
  auto old = store->LoadSpace("nao-tibetan-tap");
  ASSERT_TRUE(old.ok()) << old.error().ToString();
  ASSERT_EQ(old->demonstrations().size(), 2u);
  EXPECT_TRUE(old->demonstrations()[0].adjustments.empty());
  DanceSpace s = testing::SpaceWithProvenance();
  ASSERT_TRUE(store->Save(s).ok());
  auto back = store->LoadSpace("nao-tibetan-tap");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  testing::ExpectSameSpace(s, *back);
}

TEST(SqliteStoreTest, SaveWritesOnlyWhatIsNew) {
  TempDir dir;
  auto store = Open(dir / "space.sqlite");
  DanceSpace s = testing::LearnedBundledSpace();
  ASSERT_TRUE(store->CreateSpace(s).ok());
  auto again = store->Save(s);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->elements, 0);
  Imagine(&s, &testing::BundledCase().robot.couplings, {});
  auto more = store->Save(s);
  ASSERT_TRUE(more.ok());
  EXPECT_EQ(more->elements, 535 + 6662);
  EXPECT_EQ(more->postures, 0);
  auto back = store->LoadSpace(s.name());
  ASSERT_TRUE(back.ok());
  testing::ExpectSameSpace(s, *back);
}

TEST(SqliteStoreTest, FindsAPostureById) {
  TempDir dir;
  auto store = Open(dir / "space.sqlite");
  DanceSpace s = testing::LearnedBundledSpace();
  ASSERT_TRUE(store->CreateSpace(s).ok());
  const Posture& p = s.postures()[3];
  auto found = store->FindPosture(s.name(), p.id);
  ASSERT_TRUE(found.ok());
  ASSERT_TRUE(found->has_value());
  EXPECT_EQ((*found)->posture.name, p.name);
  EXPECT_EQ((*found)->posture.elements, p.elements);
  ASSERT_EQ((*found)->values.size(), 3u);
  auto row = s.elements(1).FindRow(p.elements[1]);
  const auto expected = s.elements(1).values(static_cast<std::size_t>(row));
  EXPECT_EQ((*found)->values[1], std::vector<double>(expected.begin(), expected.end()));
  auto missing = store->FindPosture(s.name(), 987654);
  ASSERT_TRUE(missing.ok());
  EXPECT_FALSE(missing->has_value());
  EXPECT_FALSE(store->FindPosture("no-such-space", p.id).ok());
}

TEST(SqliteStoreTest, AFailedSaveWritesNothing) {
  TempDir dir;
  auto store = Open(dir / "space.sqlite");
  DanceSpace s = testing::LearnedBundledSpace();
  ASSERT_TRUE(store->CreateSpace(s).ok());
  // New elements, then a posture naming elements that do not exist: the foreign key fails
  // after the elements were inserted, and the whole save must roll back.
  Imagine(&s, &testing::BundledCase().robot.couplings, {});
  s.AddPosture(Posture{s.NextId(), "broken", {999999, 999998, 999997}, std::nullopt, 0});
  auto saved = store->Save(s);
  ASSERT_FALSE(saved.ok());
  EXPECT_THAT(saved.error().ToString(), HasSubstr("posture"));
  auto back = store->LoadSpace(s.name());
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->elements(1).size(), 7u);
  EXPECT_EQ(back->postures().size(), 7u);
}

TEST(SqliteStoreTest, CreatingATakenNameIsAnError) {
  TempDir dir;
  auto store = Open(dir / "space.sqlite");
  DanceSpace s(testing::BundledCase().definition);
  ASSERT_TRUE(store->CreateSpace(s).ok());
  auto again = store->CreateSpace(s);
  ASSERT_FALSE(again.ok());
  EXPECT_THAT(again.error().ToString(), HasSubstr("exists already"));
  EXPECT_FALSE(store->LoadSpace("other").ok());
}

TEST(SqliteStoreTest, CorruptFileIsRefusedAndLeftUntouched) {
  TempDir dir;
  const auto path = dir / "corrupt.sqlite";
  {
    std::ofstream out(path, std::ios::binary);
    for (int i = 0; i < 4096; ++i) out.put(static_cast<char>((i * 37) % 251));
  }
  const std::string before = Bytes(path);
  auto store = OpenSqliteStore(path);
  ASSERT_FALSE(store.ok());
  EXPECT_THAT(store.error().ToString(), HasSubstr("corrupt.sqlite"));
  EXPECT_THAT(store.error().ToString(), HasSubstr("left untouched"));
  EXPECT_EQ(Bytes(path), before);
  EXPECT_FALSE(std::filesystem::exists(dir / "corrupt.sqlite-wal"));
}

TEST(SqliteStoreTest, NewerSchemaIsRefusedAndLeftUntouched) {
  TempDir dir;
  const auto path = dir / "future.sqlite";
  { Open(path); }  // a current odori database
  MakeRawDatabase(path, "PRAGMA journal_mode = DELETE; PRAGMA user_version = 99;");
  const std::string before = Bytes(path);
  auto store = OpenSqliteStore(path);
  ASSERT_FALSE(store.ok());
  EXPECT_THAT(store.error().ToString(), HasSubstr("schema version 99 is newer"));
  EXPECT_EQ(Bytes(path), before);
}

TEST(SqliteStoreTest, AnotherApplicationsDatabaseIsRefused) {
  TempDir dir;
  const auto path = dir / "other.sqlite";
  MakeRawDatabase(path, "CREATE TABLE notes (text TEXT); INSERT INTO notes VALUES ('mine');");
  const std::string before = Bytes(path);
  auto store = OpenSqliteStore(path);
  ASSERT_FALSE(store.ok());
  EXPECT_THAT(store.error().ToString(), HasSubstr("not an odori database"));
  EXPECT_EQ(Bytes(path), before);
}

TEST(SqliteStoreTest, InconsistentRowsAreReportedOnLoad) {
  TempDir dir;
  const auto path = dir / "space.sqlite";
  {
    auto store = Open(path);
    ASSERT_TRUE(store->CreateSpace(testing::LearnedBundledSpace()).ok());
  }
  MakeRawDatabase(
      path, "UPDATE element SET value_data = x'0000' WHERE id = (SELECT min(id) FROM element);");
  auto store = Open(path);
  auto back = store->LoadSpace("nao-tibetan-tap");
  ASSERT_FALSE(back.ok());
  EXPECT_THAT(back.error().ToString(), HasSubstr("value bytes"));
}

}  // namespace
}  // namespace odori::space
