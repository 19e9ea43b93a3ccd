#include "server/session/session_journal.h"

#include <gtest/gtest.h>

#include <sqlite3.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "server/session/session_replay.h"
#include "server/space/imagination.h"
#include "server/space/sqlite_store.h"
#include "server/store/schema.h"
#include "tests/server/space/test_space.h"

namespace odori::session {
namespace {

namespace fs = std::filesystem;

class JournalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("odori-journal-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    auto db = store::Database::Open(dir_ / "odori.sqlite");
    ASSERT_TRUE(db.ok()) << db.error().ToString();
    db_ = *db;
    space_ = std::make_unique<space::DanceSpace>(space::testing::LearnedBundledSpace());
    space::Imagine(space_.get(), &space::testing::BundledCase().robot.couplings, {});
  }
  void TearDown() override { fs::remove_all(dir_); }

  SessionConfig Config(int population = 4, int generations = 2) const {
    SessionConfig c;
    c.limbs = {0, 1};
    c.population = population;
    c.generations = generations;
    c.seed = 3;
    c.base = space_->postures().front().id;
    c.below_id = space_->next_id();
    return c;
  }

  // Runs a session to its end with one evaluator, journaling every command; returns them.
  StoredSession RunAndJournal(SessionJournal& journal, int population = 4, int generations = 2) {
    StoredSession stored{"s1", space_->name(), Config(population, generations), {}, {}};
    EXPECT_TRUE(journal.CreateSession("s1", space_->name(), stored.config).ok());
    auto engine = SessionEngine::Create("s1", *space_, stored.config);
    EXPECT_TRUE(engine.ok());
    auto run = [&](Command c) {
      auto out = Apply(*engine, c);
      EXPECT_TRUE(std::holds_alternative<std::vector<SessionEvent>>(out));
      JournalEntry e{static_cast<std::int64_t>(stored.commands.size()) + 1,
                     c,
                     engine->last_seq(),
                     engine->Digest(),
                     {}};
      EXPECT_TRUE(journal.Append("s1", e).ok());
      stored.commands.push_back(e);
    };
    run(JoinCommand{"e1"});
    run(StartCommand{});
    int n = 0;
    while (engine->phase() == Phase::kRunning) {
      const std::vector<std::string> order = engine->OrderOf("e1").value();
      for (const std::string& c : order) {
        ScoreCommand s;
        s.evaluator = "e1";
        s.score.candidate = c;
        s.score.score_id = "k" + std::to_string(n++);
        s.score.scores = {{"innovation", 1 + n % 10},
                          {"basic feature retention", 1 + (3 * n) % 10}};
        s.score.comment = n % 2 ? "" : "a, \"quoted\" comment";
        run(s);
      }
    }
    EXPECT_EQ(engine->phase(), Phase::kFinished);
    return stored;
  }

  fs::path dir_;
  std::shared_ptr<store::Database> db_;
  std::unique_ptr<space::DanceSpace> space_;
};

TEST_F(JournalTest, CommandsRoundTripThroughTheirJournalText) {
  ScoreCommand s;
  s.evaluator = "e7";
  s.score.candidate = "g3c1";
  s.score.score_id = "id:1";
  s.score.scores = {{"innovation", 9}, {"basic feature retention", 2}};  // not sorted
  s.score.comment = "ünïcode, \"quotes\"\n";
  // Journals written before scores were journaled without a JSON tree hold this same text.
  EXPECT_EQ(CommandToJson(s),
            nlohmann::json({{"op", "score"},
                            {"evaluator", "e7"},
                            {"candidate", "g3c1"},
                            {"score_id", "id:1"},
                            {"scores", nlohmann::json::array(
                                           {nlohmann::json::array({"innovation", 9}),
                                            nlohmann::json::array({"basic feature retention", 2})})},
                            {"comment", s.score.comment}})
                .dump());
  auto back = CommandFromJson(CommandToJson(s));
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  const auto& r = std::get<ScoreCommand>(*back);
  EXPECT_EQ(r.evaluator, "e7");
  EXPECT_EQ(r.score.scores, s.score.scores);  // order kept: the engine compares lists
  EXPECT_EQ(r.score.comment, s.score.comment);
  EXPECT_FALSE(CommandFromJson("{\"op\":\"dance\"}").ok());
  EXPECT_FALSE(CommandFromJson("{\"op\":\"join\"}").ok());
  EXPECT_FALSE(CommandFromJson("not json").ok());
}

TEST_F(JournalTest, AStoredSessionReplaysToTheSameDigests) {
  SessionJournal journal(db_);
  const StoredSession written = RunAndJournal(journal);
  auto loaded = journal.LoadSession("s1");
  ASSERT_TRUE(loaded.ok() && *loaded);
  EXPECT_EQ((*loaded)->commands.size(), written.commands.size());
  EXPECT_EQ((*loaded)->config.seed, 3u);
  auto replayed = Replay(**loaded, *space_);
  ASSERT_TRUE(replayed.ok()) << replayed.error().ToString();
  EXPECT_EQ(replayed->engine.Digest(), written.commands.back().digest);
  EXPECT_EQ(replayed->engine.phase(), Phase::kFinished);
  EXPECT_EQ(static_cast<std::int64_t>(replayed->events.size()), replayed->engine.last_seq());
}

TEST_F(JournalTest, ReplayNamesTheFirstDivergingCommand) {
  SessionJournal journal(db_);
  StoredSession stored = RunAndJournal(journal);
  stored.commands[4].digest ^= 1;
  auto replayed = Replay(stored, *space_);
  ASSERT_FALSE(replayed.ok());
  EXPECT_NE(replayed.error().message.find("command 5"), std::string::npos)
      << replayed.error().message;
  // A different seed diverges at once: the generator's state is part of the digest.
  stored = RunAndJournal(
      *std::make_unique<SessionJournal>(store::Database::Open(dir_ / "other.sqlite").value()));
  stored.config.seed = 4;
  replayed = Replay(stored, *space_);
  ASSERT_FALSE(replayed.ok());
  EXPECT_NE(replayed.error().message.find("command 1 (join e1)"), std::string::npos)
      << replayed.error().message;
}

TEST_F(JournalTest, AnOutOfSequenceJournalIsRefusedOnLoad) {
  SessionJournal journal(db_);
  RunAndJournal(journal);
  ASSERT_TRUE(db_->Exec("DELETE FROM session_command WHERE ordinal = 3", "test").ok());
  auto loaded = journal.LoadSession("s1");
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().where.find("command 4"), std::string::npos) << loaded.error().ToString();
}

TEST_F(JournalTest, ASecondSessionWithTheSameIdIsRefusedAndNothingChanges) {
  SessionJournal journal(db_);
  ASSERT_TRUE(journal.CreateSession("s1", "space", Config()).ok());
  EXPECT_FALSE(journal.CreateSession("s1", "other", Config()).ok());
  auto loaded = journal.LoadSession("s1");
  ASSERT_TRUE(loaded.ok() && *loaded);
  EXPECT_EQ((*loaded)->space, "space");
  auto missing = journal.LoadSession("s2");
  ASSERT_TRUE(missing.ok());
  EXPECT_FALSE(*missing);
}

TEST_F(JournalTest, InvitationsAreStoredHashedAndRevokedOnce) {
  SessionJournal journal(db_);
  ASSERT_TRUE(journal.CreateSession("s1", "space", Config()).ok());
  ASSERT_TRUE(journal.CreateInvitation({"e1", "s1", "Ana", std::string(64, 'a'), false, ""}).ok());
  EXPECT_FALSE(journal.CreateInvitation({"e2", "s1", "Bo", std::string(64, 'a'), false, ""}).ok())
      << "two invitations with one token hash";
  auto revoked = journal.RevokeInvitation("s1", "e1");
  ASSERT_TRUE(revoked.ok());
  EXPECT_TRUE(*revoked);
  EXPECT_FALSE(*journal.RevokeInvitation("s1", "e1"));
  EXPECT_FALSE(*journal.RevokeInvitation("s9", "e1"));
  // When each was made: the time given, or the database's now.
  ASSERT_TRUE(journal
                  .CreateInvitation(
                      {"e3", "s1", "Cy", std::string(64, 'c'), false, "2026-12-24T10:00:00.000Z"})
                  .ok());
  auto all = journal.Invitations();
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 2u);
  EXPECT_TRUE(all->at(0).id == "e1" ? all->at(0).revoked : all->at(1).revoked);
  for (const Invitation& i : *all) {
    if (i.id == "e3") {
      EXPECT_EQ(i.created_at, "2026-12-24T10:00:00.000Z");
    }
    EXPECT_EQ(i.created_at.size(), 24u) << i.created_at;  // 2026-12-24T10:00:00.000Z
  }
}

// The export's raw scores are the journal's score commands: every accepted score once, in
// commit order, with its generation (from the candidate id) and when it was committed.
TEST_F(JournalTest, RawScoresAreReadBackFromTheJournal) {
  SessionJournal journal(db_);
  // More commands than one read takes, so that every score is read across several.
  const StoredSession stored = RunAndJournal(journal, 40, 30);
  ASSERT_GT(stored.commands.size(), 1100u);
  auto scores = journal.Scores("s1");
  ASSERT_TRUE(scores.ok()) << scores.error().ToString();
  std::vector<const ScoreCommand*> sent;
  for (const JournalEntry& e : stored.commands)
    if (auto* s = std::get_if<ScoreCommand>(&e.command)) sent.push_back(s);
  ASSERT_EQ(scores->size(), sent.size());
  ASSERT_EQ(sent.size(), 1200u);  // thirty generations of forty
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const RawScore& r = (*scores)[i];
    EXPECT_EQ(r.score_id, sent[i]->score.score_id);
    EXPECT_EQ(r.evaluator, "e1");
    EXPECT_EQ(r.candidate, sent[i]->score.candidate);
    EXPECT_EQ(r.scores, sent[i]->score.scores);
    EXPECT_EQ(r.comment, sent[i]->score.comment);
    EXPECT_EQ(r.generation, GenerationOfCandidate(r.candidate).value());
    EXPECT_FALSE(r.at.empty());
  }
  EXPECT_EQ(scores->front().generation, 0);
  EXPECT_EQ(scores->back().generation, 29);
  auto none = journal.Scores("s9");
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->empty());
}

TEST(DigestTextTest, IsSixteenLowercaseHexDigits) {
  EXPECT_EQ(DigestText(0), "0000000000000000");
  EXPECT_EQ(DigestText(0x0123456789abcdefull), "0123456789abcdef");
  EXPECT_EQ(DigestText(0xfedcba9876543210ull), "fedcba9876543210");
  EXPECT_EQ(DigestText(~0ull), "ffffffffffffffff");
}

TEST(CandidateIdTest, NamesItsGenerationAndNothingElseParses) {
  EXPECT_EQ(GenerationOfCandidate(CandidateId(0, 0)), 0);
  EXPECT_EQ(GenerationOfCandidate(CandidateId(37, 1012)), 37);
  for (const char* bad : {"", "g", "gc", "g1c", "gc1", "x1c1", "g1x1", "g-1c0", "g1c0 ",
                          "g12345678901c0", "g1c0c1"})
    EXPECT_FALSE(GenerationOfCandidate(bad)) << bad;
}

// A database of schema version 3 kept each score twice, in the journal and in a table of its
// own; opened now, the table is gone and the same scores come from the journal.
TEST(JournalMigrationTest, AVersion3DatabaseKeepsItsScoresInTheJournal) {
  const fs::path dir = fs::temp_directory_path() / "odori-journal-migration";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "old.sqlite";
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &raw), SQLITE_OK);
    for (int v = 0; v < 3; ++v)
      ASSERT_EQ(sqlite3_exec(raw, store::Migrations()[v], nullptr, nullptr, nullptr), SQLITE_OK);
    const char* rows = R"sql(
      PRAGMA user_version = 3; PRAGMA application_id = 1868853106;
      INSERT INTO session (id, space, config) VALUES ('s1', 'demo', '{}');
      INSERT INTO session_command (session, ordinal, command, last_seq, digest, at) VALUES
        ('s1', 1, '{"op":"start"}', 2, '0000000000000001', '2026-01-01T00:00:00Z'),
        ('s1', 2, '{"candidate":"g0c1","comment":"","evaluator":"e1","op":"score","score_id":"zz","scores":[["innovation",4]]}',
         3, '0000000000000002', '2026-01-01T00:00:01Z'),
        ('s1', 3, '{"candidate":"g1c0","comment":"nice","evaluator":"e2","op":"score","score_id":"aa","scores":[["innovation",7]]}',
         4, '0000000000000003', '2026-01-01T00:00:02Z');
      INSERT INTO score (session, generation, score_id, evaluator, candidate, scores, comment, at)
        VALUES ('s1', 0, 'zz', 'e1', 'g0c1', '[["innovation",4]]', '', '2026-01-01T00:00:01Z'),
               ('s1', 1, 'aa', 'e2', 'g1c0', '[["innovation",7]]', 'nice', '2026-01-01T00:00:02Z');
    )sql";
    ASSERT_EQ(sqlite3_exec(raw, rows, nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(raw);
  }
  auto db = store::Database::Open(file);
  ASSERT_TRUE(db.ok()) << db.error().ToString();
  sqlite3_stmt* table = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2((*db)->handle(),
                               "SELECT count(*) FROM sqlite_schema WHERE name = 'score'", -1,
                               &table, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(table), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(table, 0), 0);
  sqlite3_finalize(table);
  SessionJournal journal(*db);
  auto scores = journal.Scores("s1");
  ASSERT_TRUE(scores.ok()) << scores.error().ToString();
  ASSERT_EQ(scores->size(), 2u);
  EXPECT_EQ((*scores)[0].score_id, "zz");
  EXPECT_EQ((*scores)[0].generation, 0);
  EXPECT_EQ((*scores)[0].at, "2026-01-01T00:00:01Z");
  EXPECT_EQ((*scores)[1].score_id, "aa");
  EXPECT_EQ((*scores)[1].generation, 1);
  EXPECT_EQ((*scores)[1].evaluator, "e2");
  EXPECT_EQ((*scores)[1].comment, "nice");
  EXPECT_EQ((*scores)[1].scores, (std::vector<std::pair<std::string, int>>{{"innovation", 7}}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace odori::session
