#include "server/service/completion_queue.h"

namespace odori::service {

void CompletionQueue::Add(std::function<void()> task) {
  bool first = false;
  {
    std::lock_guard lock(mutex_);
    first = tasks_.empty();
    tasks_.push_back(std::move(task));
  }
  if (first) post_([this] { RunAll(); });
}

void CompletionQueue::RunAll() {
  std::vector<std::function<void()>> tasks;
  {
    std::lock_guard lock(mutex_);
    tasks.swap(tasks_);
  }
  for (auto& task : tasks) task();
}

}  // namespace odori::service
