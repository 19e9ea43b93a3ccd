#include "server/store/commit_queue.h"

#include <chrono>
#include <vector>

namespace odori::store {
namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

// Why the writer finishes what the checkpointer started: SQLite rewinds the WAL only when a
// checkpoint has copied every frame in it, and under steady writes the checkpointer never
// catches up (frames are appended while it copies). The WAL then grows without bound, and every
// commit appends to a longer file, whose syncs stall for tens of milliseconds. The checkpointer
// copies the bulk on its own connection; the writer, between two transactions, copies the few
// frames appended meanwhile, so that its next transaction starts the WAL from its beginning.
// Should the checkpointer fall far behind, the writer copies everything itself.

CommitQueue::CommitQueue(std::shared_ptr<Database> db, std::size_t max_batch)
    : db_(std::move(db)), max_batch_(max_batch) {
  const bool own_checkpoints = db_->TakeOverCheckpoints().ok();
  writer_ = std::thread([this] { WriterLoop(); });
  if (own_checkpoints) checkpointer_ = std::thread([this] { CheckpointLoop(); });
}

CommitQueue::~CommitQueue() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  checkpoint_wake_.notify_all();
  writer_.join();
  if (checkpointer_.joinable()) checkpointer_.join();
}

void CommitQueue::CheckpointLoop() {
  auto connection = Database::Open(db_->path());
  for (;;) {
    std::unique_lock lock(mutex_);
    checkpoint_wake_.wait(lock, [&] { return stopping_ || checkpoint_due_; });
    if (stopping_ && !checkpoint_due_) break;
    checkpoint_due_ = false;
    lock.unlock();
    if (connection.ok()) (void)(*connection)->Checkpoint();  // best effort: retried next time
    lock.lock();
    checkpoint_copied_ = true;
  }
  if (connection.ok()) (void)(*connection)->Checkpoint();
}

void CommitQueue::Submit(Write write, Done done) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back({std::move(write), std::move(done)});
  }
  wake_.notify_one();
}

void CommitQueue::Flush() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [&] { return queue_.empty() && !busy_; });
}

CommitQueue::Stats CommitQueue::stats() const {
  std::lock_guard lock(mutex_);
  Stats s = stats_;
  s.waiting = queue_.size();
  return s;
}

void CommitQueue::WriterLoop() {
  std::vector<Item> batch;
  std::vector<Result<void>> outcomes;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      busy_ = false;
      if (queue_.empty()) idle_.notify_all();
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, and everything is written
      busy_ = true;
      if (checkpoint_copied_) {
        checkpoint_copied_ = false;
        lock.unlock();
        WriterCheckpoint(false);  // best effort: the checkpointer tries again at the next mark
        lock.lock();
      }
      batch.clear();
      while (!queue_.empty() && batch.size() < max_batch_) {
        batch.push_back(std::move(queue_.front()));
        queue_.pop_front();
      }
    }
    outcomes.assign(batch.size(), Result<void>{});
    bool any = false;
    for (const Item& item : batch) any = any || static_cast<bool>(item.write);
    const auto started = Clock::now();
    Result<void> began = any ? db_->Begin() : Result<void>{};
    if (began.ok() && any) {
      for (std::size_t i = 0; i < batch.size(); ++i) {
        if (!batch[i].write) continue;
        outcomes[i] = InTransaction(*db_, [&] { return batch[i].write(*db_); });
      }
      if (auto c = db_->Commit(); !c.ok()) {
        db_->Rollback();
        for (Result<void>& o : outcomes)
          if (o.ok()) o = c.error();
      }
    } else if (!began.ok()) {
      for (Result<void>& o : outcomes) o = began.error();
    }
    const double committing = SecondsSince(started);
    std::uint64_t failed = 0;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      if (!outcomes[i].ok()) ++failed;
      if (batch[i].done) batch[i].done(std::move(outcomes[i]));
    }
    bool copy_every_frame = false;
    {
      std::lock_guard lock(mutex_);
      stats_.writes += batch.size();
      stats_.transactions += any ? 1 : 0;
      if (any) stats_.commit_seconds.Observe(committing);
      stats_.failed += failed;
      if (db_->wal_pages() >= kWriterCheckpointPages) {
        copy_every_frame = true;
        checkpoint_copied_ = false;
      } else if (db_->wal_pages() >= kCheckpointPages && !checkpoint_due_ &&
                 !checkpoint_copied_) {
        checkpoint_due_ = true;
        checkpoint_wake_.notify_one();
      }
    }
    // Rare: the checkpointer is far behind. Waits for it, copies the rest.
    if (copy_every_frame) WriterCheckpoint(true);
  }
}

void CommitQueue::WriterCheckpoint(bool every_frame) {
  const auto start = Clock::now();
  (void)db_->Checkpoint(every_frame);
  const double took = SecondsSince(start);
  std::lock_guard lock(mutex_);
  stats_.writer_checkpoint_seconds.Observe(took);
}

}  // namespace odori::store
