#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace odori::app {

/// A one-line progress bar on stderr, drawn only when stderr is a terminal (so logs and pipes
/// stay clean). Redraws at most ten times a second.
class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void Update(std::int64_t done, std::int64_t total);
  /// Clears the line.
  void Finish();

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace odori::app
