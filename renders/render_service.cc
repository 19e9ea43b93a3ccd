#include "renders/render_service.h"

#include <chrono>
#include <cstring>
#include <sstream>
#include <thread>

#include "renders/render_process.h"
#include "renders/renderer.h"

namespace odori::renders {

RenderService::RenderService(Options options) : options_(options) {}

Result<std::unique_ptr<RenderService>> RenderService::Start(Options options) {
  if (options.workers < 1) return Fail("render service", "needs at least one worker");
  std::unique_ptr<RenderService> service(new RenderService(options));
  std::vector<std::future<Result<void>>> ready;
  for (int i = 0; i < options.workers; ++i) {
    std::promise<Result<void>> promise;
    ready.push_back(promise.get_future());
    service->workers_.emplace_back(&RenderService::WorkerLoop, service.get(), std::move(promise));
  }
  for (auto& r : ready) {
    Result<void> ok = r.get();
    if (!ok.ok()) return ok.error();  // the destructor stops the workers that did start
  }
  return service;
}

RenderService::~RenderService() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

std::string RenderService::CacheKey(const RenderJob& job) {
  // Doubles in hex keep every bit: two postures share a key only if they are identical.
  std::ostringstream key;
  key << std::hexfloat << job.robot_key << '|';
  for (Eigen::Index i = 0; i < job.q.size(); ++i) key << job.q[i] << ',';
  const PostureView& v = job.view;
  key << '|' << ViewName(v.view) << '|' << v.settings.width << 'x' << v.settings.height << '|'
      << static_cast<int>(v.settings.antialiasing) << v.settings.shadow << v.settings.shading
      << v.settings.floor << v.sheet << '|';
  if (v.camera)
    key << v.camera->position.transpose() << ' ' << v.camera->target.transpose() << ' '
        << v.camera->up.transpose() << ' ' << v.camera->fov_y_deg;
  key << '|';
  if (v.frame) key << v.frame->min().transpose() << ' ' << v.frame->max().transpose();
  key << '|' << v.scene.face << '|';
  for (const std::string& j : v.scene.highlight_joints) key << j << ',';
  if (v.scene.root_pose) key << '|' << v.scene.root_pose->matrix().reshaped().transpose();
  key << '|' << v.caption << '|' << (job.raw ? -1 : static_cast<int>(job.format));
  return key.str();
}

void RenderService::Submit(RenderJob job, std::function<void(Result<RenderedImage>)> done) {
  const std::string key = CacheKey(job);
  std::unique_lock<std::mutex> lock(mutex_);
  if (auto hit = cache_.find(key); hit != cache_.end()) {
    lru_.splice(lru_.begin(), lru_, hit->second.lru);
    RenderedImage image = hit->second.image;
    image.from_cache = true;
    ++metrics_.cache_hits;
    lock.unlock();
    done(std::move(image));
    return;
  }
  if (auto pending = pending_.find(key); pending != pending_.end()) {
    // Being drawn already: wait for that picture instead of drawing it again.
    pending->second.waiters.push_back(std::move(done));
    ++metrics_.cache_hits;
    return;
  }
  Pending& p = pending_[key];
  p.job = std::move(job);
  p.waiters.push_back(std::move(done));
  queue_.push_back(key);
  lock.unlock();
  wake_.notify_one();
}

std::future<Result<RenderedImage>> RenderService::Submit(RenderJob job) {
  auto promise = std::make_shared<std::promise<Result<RenderedImage>>>();
  auto future = promise->get_future();
  Submit(std::move(job), [promise](Result<RenderedImage> r) { promise->set_value(std::move(r)); });
  return future;
}

RenderMetrics RenderService::metrics() const {
  std::lock_guard<std::mutex> lock(mutex_);
  RenderMetrics m = metrics_;
  m.queue_length = queue_.size();
  m.in_flight = pending_.size();
  m.cache_entries = cache_.size();
  return m;
}

void RenderService::WorkerLoop(std::promise<Result<void>> ready) {
  // Each worker owns its context for its whole life: GL contexts belong to one thread. In a
  // process of its own, a worker that shares the cores with others rasterizes on one thread.
  std::unique_ptr<SceneRenderer> renderer;
  if (options_.worker_processes) {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    RenderProcess::Options worker;
    worker.rasterizer_threads = options_.workers >= cores ? 0 : -1;
    auto process = RenderProcess::Start(worker);
    if (process.ok()) {
      renderer = std::move(*process);
      std::lock_guard<std::mutex> lock(mutex_);
      ++metrics_.worker_processes;
    }
  }
  if (!renderer) {
    auto local = Renderer::Create();
    if (!local.ok()) {
      ready.set_value(local.error());
      return;
    }
    renderer = std::move(*local);
  }
  ready.set_value({});
  while (true) {
    std::string key;
    RenderJob job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, and nothing left to draw
      key = std::move(queue_.front());
      queue_.pop_front();
      job = pending_.at(key).job;
    }
    const auto start = std::chrono::steady_clock::now();
    Result<RenderedImage> result = [&]() -> Result<RenderedImage> {
      if (!job.model) return Fail("render job", "has no robot model");
      auto image = RenderPosture(*renderer, *job.model, job.q, job.view);
      if (!image.ok()) return image.error();
      RenderedImage out;
      out.format = job.format;
      out.width = image->width;
      out.height = image->height;
      if (job.raw) {
        out.pixels = std::make_shared<const Image>(std::move(*image));
        return out;
      }
      auto bytes = EncodeImage(*image, job.format);
      if (!bytes.ok()) return bytes.error();
      out.bytes = std::make_shared<const std::vector<std::uint8_t>>(std::move(*bytes));
      return out;
    }();
    if (result.ok())
      result->render_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
    // A video's frames are asked for once: kept, they would push the pictures out.
    Finish(key, std::move(result), !job.raw);
  }
}

void RenderService::Finish(const std::string& key, Result<RenderedImage> result, bool keep) {
  std::vector<Callback> waiters;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    waiters = std::move(pending_.at(key).waiters);
    pending_.erase(key);
    if (result.ok()) {
      ++metrics_.rendered;
      metrics_.render_seconds += result->render_ms / 1000.0;
      metrics_.last_render_ms = result->render_ms;
      if (keep) Insert(key, *result);
    } else {
      ++metrics_.failed;
    }
  }
  for (Callback& w : waiters) w(result);
}

namespace {

std::size_t SizeOf(const RenderedImage& image) {
  return image.bytes ? image.bytes->size() : image.pixels->rgb.size();
}

}  // namespace

void RenderService::Insert(const std::string& key, const RenderedImage& image) {
  const std::size_t size = SizeOf(image);
  if (size > options_.cache_bytes) return;
  lru_.push_front(key);
  cache_[key] = CacheEntry{image, lru_.begin()};
  metrics_.cache_bytes += size;
  // Drop the least recently used pictures beyond the budget.
  while (metrics_.cache_bytes > options_.cache_bytes && !lru_.empty()) {
    auto victim = cache_.find(lru_.back());
    metrics_.cache_bytes -= SizeOf(victim->second.image);
    cache_.erase(victim);
    lru_.pop_back();
  }
}

}  // namespace odori::renders
