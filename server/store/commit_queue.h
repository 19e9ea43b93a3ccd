#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "common/latency_histogram.h"
#include "common/result.h"
#include "server/store/sqlite_database.h"

namespace odori::store {

/// Group commit: writes submitted from any thread are run in order by one writer thread, which
/// packs everything waiting into one transaction (each write in its own savepoint, so one that
/// fails leaves the others) and syncs once for all of them. A write's `done` runs on the writer
/// thread after its transaction is durable, or with the Error that kept it from being so.
class CommitQueue {
 public:
  using Write = std::function<Result<void>(Database&)>;
  using Done = std::function<void(Result<void>)>;

  struct Stats {
    std::uint64_t writes = 0;
    std::uint64_t transactions = 0;
    std::uint64_t failed = 0;
    std::size_t waiting = 0;
    LatencyHistogram commit_seconds;             ///< each transaction, its sync included
    LatencyHistogram writer_checkpoint_seconds;  ///< checkpoints the writer finished itself
  };

  /// A WAL of this many pages is copied back into the database file, by a thread of its own.
  static constexpr int kCheckpointPages = 1000;
  /// A WAL this long (that thread has fallen behind) is copied back by the writer itself, before
  /// anything more is written: the WAL never grows much beyond it.
  static constexpr int kWriterCheckpointPages = 4 * kCheckpointPages;

  /// The queue owns the connection from now on; no other thread may use it. Checkpoints run on
  /// a connection of their own in a thread of their own, so that no commit waits for one.
  explicit CommitQueue(std::shared_ptr<Database> db, std::size_t max_batch = 1024);
  /// Commits everything submitted, then stops the writer.
  ~CommitQueue();
  CommitQueue(const CommitQueue&) = delete;
  CommitQueue& operator=(const CommitQueue&) = delete;

  /// `write` may be empty: `done` then runs once everything submitted before is durable.
  void Submit(Write write, Done done);
  /// Blocks until everything submitted so far is committed and its `done` has run.
  void Flush();
  [[nodiscard]] Stats stats() const;

 private:
  struct Item {
    Write write;
    Done done;
  };
  void WriterLoop();
  /// Checkpoints on the writer's connection (called without the lock) and times it.
  void WriterCheckpoint(bool every_frame);
  void CheckpointLoop();

  std::shared_ptr<Database> db_;
  std::size_t max_batch_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::deque<Item> queue_;
  bool busy_ = false;
  bool stopping_ = false;
  Stats stats_;
  std::condition_variable checkpoint_wake_;
  bool checkpoint_due_ = false;
  /// The checkpointer has copied the bulk of the WAL; the writer copies the rest.
  bool checkpoint_copied_ = false;
  std::thread writer_, checkpointer_;
};

}  // namespace odori::store
