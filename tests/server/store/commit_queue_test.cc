#include "server/store/commit_queue.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>

namespace odori::store {
namespace {

namespace fs = std::filesystem;

class CommitQueueTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ =
        fs::temp_directory_path() /
        ("odori-commit-" +
         std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".sqlite");
    fs::remove(path_);
    auto db = Database::Open(path_);
    ASSERT_TRUE(db.ok()) << db.error().ToString();
    ASSERT_TRUE((*db)->Exec("CREATE TABLE t (k INTEGER PRIMARY KEY, v TEXT)", "test").ok());
    db_ = *db;
  }
  void TearDown() override {
    fs::remove(path_);
    fs::remove(path_.string() + "-wal");
    fs::remove(path_.string() + "-shm");
  }

  static CommitQueue::Write Insert(int k) {
    return [k](Database& db) -> Result<void> {
      const std::string sql = "INSERT INTO t VALUES (" + std::to_string(k) + ", 'x')";
      return db.Exec(sql.c_str(), "insert " + std::to_string(k));
    };
  }

  std::int64_t Count() {
    auto reader = Database::Open(path_);
    Statement s((*reader)->handle(), "SELECT count(*) FROM t");
    return s.Step() == SQLITE_ROW ? s.Int(0) : -1;
  }

  fs::path path_;
  std::shared_ptr<Database> db_;
};

TEST_F(CommitQueueTest, EveryWriteIsDurableBeforeItsDoneRunsAndBatchesShareTransactions) {
  std::atomic<int> done{0}, failed{0};
  {
    CommitQueue queue(db_);
    for (int k = 0; k < 2000; ++k)
      queue.Submit(Insert(k), [&](Result<void> r) { (r.ok() ? done : failed)++; });
    queue.Flush();
    EXPECT_EQ(done.load(), 2000);
    EXPECT_EQ(Count(), 2000) << "a second connection sees every acknowledged write";
    const auto stats = queue.stats();
    EXPECT_EQ(stats.writes, 2000u);
    EXPECT_LT(stats.transactions, 2000u) << "no group commit happened";
    EXPECT_EQ(stats.commit_seconds.count(), stats.transactions) << "each transaction is timed";
    EXPECT_GT(stats.commit_seconds.sum(), 0.0);
  }
  EXPECT_EQ(failed.load(), 0);
}

TEST_F(CommitQueueTest, AFailingWriteLeavesTheOthersOfItsBatch) {
  CommitQueue queue(db_);
  std::vector<bool> outcome(5);
  for (int i = 0; i < 5; ++i) {
    // The third write inserts a key the first took.
    queue.Submit(Insert(i == 2 ? 0 : i), [&, i](Result<void> r) { outcome[i] = r.ok(); });
  }
  queue.Flush();
  EXPECT_EQ(outcome, (std::vector<bool>{true, true, false, true, true}));
  EXPECT_EQ(Count(), 4);
}

TEST_F(CommitQueueTest, AWriteFailingHalfwayLeavesNothingOfItself) {
  CommitQueue queue(db_);
  bool ok = true;
  queue.Submit(
      [](Database& db) -> Result<void> {
        auto first = db.Exec("INSERT INTO t VALUES (10, 'a')", "first");
        if (!first.ok()) return first;
        return db.Exec("INSERT INTO nowhere VALUES (1)", "second");
      },
      [&](Result<void> r) { ok = r.ok(); });
  queue.Flush();
  EXPECT_FALSE(ok);
  EXPECT_EQ(Count(), 0);
}

TEST_F(CommitQueueTest, AnEmptyWriteAnswersOnceEverythingBeforeIsDurable) {
  CommitQueue queue(db_);
  std::vector<int> order;
  std::int64_t seen = -1;
  for (int k = 0; k < 50; ++k)
    queue.Submit(Insert(k), [&, k](Result<void>) { order.push_back(k); });
  queue.Submit({}, [&](Result<void> r) {
    EXPECT_TRUE(r.ok());
    order.push_back(-1);
    seen = Count();
  });
  queue.Flush();
  ASSERT_EQ(order.size(), 51u);
  EXPECT_EQ(order.back(), -1);
  EXPECT_EQ(seen, 50);
}

// Under writes that never pause, a checkpoint running beside the writer never finds the WAL
// still; without the writer's part in checkpoints the WAL grows by everything written.
TEST_F(CommitQueueTest, TheWalStaysBoundedUnderWritesThatNeverPause) {
  constexpr int kWrites = 12000;  // each about one page: three times the writer's bound
  constexpr int kChains = 4;      // writes in flight at any time
  const std::string row(3000, 'v');
  std::atomic<int> submitted{0}, failed{0};
  {
    CommitQueue queue(db_);
    std::function<void()> next = [&] {
      const int k = submitted++;
      if (k >= kWrites) return;
      queue.Submit(
          [k, &row](Database& db) -> Result<void> {
            Statement s(db.handle(), "INSERT INTO t VALUES (?, ?)");
            s.Bind(1, std::int64_t{k}).Bind(2, row);
            return s.Run() ? Result<void>{} : db.Failure("insert " + std::to_string(k));
          },
          [&](Result<void> r) {
            if (!r.ok()) ++failed;
            next();  // from the writer's thread: the queue is never empty meanwhile
          });
    };
    for (int c = 0; c < kChains; ++c) next();
    queue.Flush();
    EXPECT_GT(queue.stats().writer_checkpoint_seconds.count(), 0u)
        << "the writer finished no checkpoint of the checkpointer's";
  }
  EXPECT_EQ(failed.load(), 0);
  EXPECT_EQ(Count(), kWrites);
  // A WAL frame is a page and a 24-byte header; the bound allows one more batch.
  const auto frame = static_cast<std::uintmax_t>(4096 + 24);
  const auto wal = fs::file_size(path_.string() + "-wal");
  EXPECT_LE(wal, (CommitQueue::kWriterCheckpointPages + 64) * frame)
      << "the WAL grew to " << wal / frame << " frames";
}

TEST_F(CommitQueueTest, TheDestructorCommitsWhatWasSubmitted) {
  {
    CommitQueue queue(db_);
    for (int k = 0; k < 100; ++k) queue.Submit(Insert(k), {});
  }
  EXPECT_EQ(Count(), 100);
}

}  // namespace
}  // namespace odori::store
