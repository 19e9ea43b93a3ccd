#pragma once

#include <functional>
#include <mutex>
#include <vector>

namespace odori::service {

/// Work finished on another thread (a commit, a render, a lesson, an export) comes back to the
/// service thread through here: in bunches, so that one post wakes the service thread for
/// everything that finished meanwhile, not one per score.
class CompletionQueue {
 public:
  /// Runs a task on the service thread (the transport's).
  using Post = std::function<void(std::function<void()>)>;

  explicit CompletionQueue(Post post) : post_(std::move(post)) {}
  CompletionQueue(const CompletionQueue&) = delete;
  CompletionQueue& operator=(const CompletionQueue&) = delete;

  /// From any thread: `task` runs on the service thread, after those added before it.
  void Add(std::function<void()> task);

 private:
  void RunAll();

  Post post_;
  std::mutex mutex_;
  std::vector<std::function<void()>> tasks_;
};

}  // namespace odori::service
