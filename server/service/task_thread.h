#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

namespace odori::service {

/// One thread that runs tasks in the order they were posted, so that slow work (training a
/// session's machine evaluator) never holds up the service thread. Stopping (the destructor)
/// lets the running task finish and drops those not begun.
class TaskThread {
 public:
  TaskThread();
  ~TaskThread();
  TaskThread(const TaskThread&) = delete;
  TaskThread& operator=(const TaskThread&) = delete;

  /// From any thread.
  void Post(std::function<void()> task);

 private:
  void Work();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::thread worker_;  ///< last: it starts once everything above exists
};

}  // namespace odori::service
