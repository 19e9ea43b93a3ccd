#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "common/result.h"
#include "renders/image_io.h"
#include "renders/posture_render.h"
#include "sim/robot/robot_model.h"

namespace odori::renders {

/// One picture to make: a robot at a configuration, seen one way, encoded one way.
struct RenderJob {
  /// Names the robot in the cache key (e.g. the URDF's content hash); jobs with the same key
  /// must use the same model.
  std::string robot_key;
  /// Precondition: outlives the job. Models are immutable and shared between workers.
  const robot::RobotModel* model = nullptr;
  Eigen::VectorXd q;
  PostureView view;
  ImageFormat format = ImageFormat::kPng;
  /// Hand back the pixels instead of encoded bytes (video frames are encoded by the video);
  /// such frames are not cached.
  bool raw = false;
};

/// An encoded picture, shared between everyone who asked for it.
struct RenderedImage {
  std::shared_ptr<const std::vector<std::uint8_t>> bytes;  ///< null for raw jobs
  std::shared_ptr<const Image> pixels;                     ///< raw jobs only
  ImageFormat format = ImageFormat::kPng;
  int width = 0;
  int height = 0;
  bool from_cache = false;  ///< true when no worker drew it for this request
  double render_ms = 0.0;   ///< drawing and encoding time when it was made
};

/// Counters for metrics endpoints; a consistent snapshot.
struct RenderMetrics {
  std::size_t queue_length = 0;  ///< jobs waiting for a worker
  std::size_t in_flight = 0;     ///< distinct pictures being drawn or waiting
  std::uint64_t rendered = 0;    ///< pictures drawn
  std::uint64_t cache_hits = 0;  ///< requests answered from the cache or by joining a pending job
  std::uint64_t failed = 0;
  std::size_t cache_entries = 0;
  std::size_t cache_bytes = 0;
  double render_seconds = 0.0;  ///< total drawing + encoding time
  double last_render_ms = 0.0;
  int worker_processes = 0;  ///< workers drawing in a process of their own
};

/// A pool of render workers, each with its own GL context (in a worker process of its own unless
/// asked otherwise), behind a job queue, with a cache keyed
/// by (robot, posture, view, size, format): a picture asked for twice is drawn once, even when
/// the second request arrives while the first is still being drawn.
class RenderService {
 public:
  struct Options {
    int workers = 2;
    std::size_t cache_bytes = 256u << 20;  ///< least recently used pictures are dropped beyond it
    /// Each worker draws in a process of its own (`RenderProcess`), so that workers draw in
    /// parallel; a worker whose process cannot start draws in this process instead (counted in
    /// `RenderMetrics::worker_processes`).
    bool worker_processes = true;
  };

  /// Starts the workers; each makes its context before Start returns, so the first job does not
  /// pay for it. Error if a context cannot be made.
  static Result<std::unique_ptr<RenderService>> Start(Options options);
  /// Finishes the jobs already queued, then stops the workers.
  ~RenderService();
  RenderService(const RenderService&) = delete;
  RenderService& operator=(const RenderService&) = delete;

  /// Queues a job; the callback runs on a worker thread (or at once, on a cache hit, on the
  /// caller's) with the picture or an Error naming what was wrong with the job.
  void Submit(RenderJob job, std::function<void(Result<RenderedImage>)> done);
  /// The same, delivered through a future.
  std::future<Result<RenderedImage>> Submit(RenderJob job);

  [[nodiscard]] RenderMetrics metrics() const;
  /// The cache key of a job (exposed for tests and logs).
  static std::string CacheKey(const RenderJob& job);

 private:
  using Callback = std::function<void(Result<RenderedImage>)>;
  struct Pending {
    RenderJob job;
    std::vector<Callback> waiters;
  };
  struct CacheEntry {
    RenderedImage image;
    std::list<std::string>::iterator lru;
  };

  explicit RenderService(Options options);
  void WorkerLoop(std::promise<Result<void>> ready);
  /// Hands the result to those waiting for it, and caches it when `keep`.
  void Finish(const std::string& key, Result<RenderedImage> result, bool keep);
  void Insert(const std::string& key, const RenderedImage& image);

  Options options_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::deque<std::string> queue_;                     // keys of pending jobs, in order
  std::unordered_map<std::string, Pending> pending_;  // queued or being drawn
  std::unordered_map<std::string, CacheEntry> cache_;
  std::list<std::string> lru_;  // most recent first
  RenderMetrics metrics_;
  std::vector<std::thread> workers_;
};

}  // namespace odori::renders
