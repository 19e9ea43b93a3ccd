#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include "common/latency_histogram.h"

namespace odori::service {

/// The server's counters, rendered in the Prometheus text exposition format for GET /metrics.
/// Safe to update from any thread.
class Metrics {
 public:
  void ConnectionOpened();
  void ConnectionClosed();
  void Message(const std::string& type);
  void ErrorReply(const std::string& code);
  void ScoreAccepted();
  void RequestLatency(const std::string& type, double seconds);
  void RenderLatency(double seconds);
  /// A session's machine evaluator trained (on the learning thread) in this long.
  void MachineLearned(double seconds);

  /// Gauges measured elsewhere are passed in when the page is made.
  struct Gauges {
    std::size_t sessions = 0;
    std::size_t render_queue = 0;
    std::size_t render_in_flight = 0;
    std::uint64_t rendered = 0;
    std::uint64_t render_cache_hits = 0;
    int render_worker_processes = 0;
    std::uint64_t routines_danced = 0;     ///< routines planned and danced in Bullet
    std::size_t routine_cache_bytes = 0;   ///< videos and reports kept for the next asking
    double routine_dance_seconds = 0.0;    ///< wall time planning and dancing them ...
    double routine_render_seconds = 0.0;   ///< ... and drawing their videos
    std::size_t commit_waiting = 0;
    std::uint64_t commits = 0;
    std::uint64_t committed_writes = 0;
    LatencyHistogram commit_seconds;            ///< each transaction, its sync included
    LatencyHistogram writer_checkpoint_seconds; ///< the writer's own share of checkpoints
  };
  [[nodiscard]] std::string Text(const Gauges& gauges) const;
  [[nodiscard]] std::uint64_t open_connections() const;

 private:
  mutable std::mutex mutex_;
  std::uint64_t open_ = 0, opened_ = 0;
  std::uint64_t scores_ = 0;
  std::map<std::string, std::uint64_t> messages_, errors_;
  std::map<std::string, LatencyHistogram> requests_;
  LatencyHistogram renders_;
  LatencyHistogram learning_;
};

}  // namespace odori::service
