#include "server/service/routine_showcase.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "renders/routine_render.h"
#include "sim/playback/plan_and_play.h"
#include "sim/playback/playback_json.h"

namespace odori::service {

RoutineShowcase::RoutineShowcase(renders::RenderService* renders, int width, int height, double fps,
                                 std::size_t keep_bytes)
    : renders_(renders),
      width_(width),
      height_(height),
      fps_(fps),
      keep_bytes_(keep_bytes),
      worker_([this] { Work(); }) {}

RoutineShowcase::~RoutineShowcase() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void RoutineShowcase::Submit(Job job, Done done) {
  std::unique_lock lock(mutex_);
  if (auto it = shown_.find(job.key); it != shown_.end()) {
    recent_.splice(recent_.begin(), recent_, it->second.recent);
    const Result<RoutineShowing> result = it->second.result;
    lock.unlock();
    return done(result);
  }
  auto& waiting = waiting_[job.key];
  waiting.push_back(std::move(done));
  if (waiting.size() == 1) queue_.push_back(std::move(job));
  wake_.notify_one();
}

void RoutineShowcase::Work() {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) break;
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    Result<RoutineShowing> result = Show(job);
    const std::size_t bytes = result.ok()
                                  ? result->webp.size() + result->mp4.size() +
                                        result->report_json.size() + result->fall_reason.size()
                                  : result.error().message.size();
    std::vector<Done> waiting;
    {
      std::lock_guard lock(mutex_);
      ++stats_.danced;
      if (result.ok()) {
        stats_.dance_seconds += result->dance_seconds;
        stats_.render_seconds += result->render_seconds;
      }
      if (auto again = shown_.find(job.key); again != shown_.end()) {
        stats_.kept_bytes -= again->second.bytes;
        recent_.erase(again->second.recent);
        shown_.erase(again);
      }
      recent_.push_front(job.key);
      shown_.insert_or_assign(job.key, Kept{result, recent_.begin(), bytes});
      stats_.kept_bytes += bytes;
      // Forget the least recently asked for, keeping at least the one just shown.
      while (stats_.kept_bytes > keep_bytes_ && recent_.size() > 1) {
        auto oldest = shown_.find(recent_.back());
        stats_.kept_bytes -= oldest->second.bytes;
        shown_.erase(oldest);
        recent_.pop_back();
      }
      waiting = std::move(waiting_[job.key]);
      waiting_.erase(job.key);
    }
    for (const Done& done : waiting) done(result);
  }
  // Whoever still waits hears that the server stopped.
  const Result<RoutineShowing> stopped = Error{"routine", kStopping};
  for (auto& [key, waiting] : waiting_)
    for (const Done& done : waiting) done(stopped);
}

RoutineShowcase::Stats RoutineShowcase::stats() const {
  std::lock_guard lock(mutex_);
  Stats s = stats_;
  s.kept = shown_.size();
  return s;
}

Result<RoutineShowing> RoutineShowcase::Show(const Job& job) const {
  const auto started = std::chrono::steady_clock::now();
  auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  playback::PlaybackOptions options;
  options.record_states = renders_ != nullptr;
  options.state_period = 1.0 / fps_;
  ODORI_ASSIGN_OR_RETURN(played, playback::PlanAndPlay(*job.model, job.keyposes, {}, options));
  // How it fits its rhythm: the music's beats, or its own keypose times without music.
  std::vector<double> beats = job.music_beats;
  const bool on_music = !beats.empty();
  if (!on_music)
    for (const robot::Keypose& k : job.keyposes) beats.push_back(k.time);
  std::vector<std::string> feet;
  for (const balance::Foot& f : played.feet) feet.push_back(f.sole_name);
  const playback::DanceFit fit = playback::MeasureDanceFit(
      played.plan, played.report, feet, std::move(beats), on_music ? "music" : "steps");
  RoutineShowing showing;
  showing.report_json = playback::ReportJson({job.title, job.space, job.model->name()}, *job.model,
                                             played.plan, options, played.report, &fit);
  showing.beat_alignment = fit.beat_alignment;
  showing.foot_skating = fit.skating.fraction;
  showing.fell = played.report.fell || played.report.exploded;
  showing.fall_time = played.report.fell ? played.report.fall_time : played.report.explode_time;
  showing.fall_reason = played.report.fell       ? played.report.fall_reason
                        : played.report.exploded ? "unstable simulation"
                                                 : "";
  showing.dance_seconds = seconds_since(started);
  if (!renders_) return showing;
  const auto rendering = std::chrono::steady_clock::now();
  std::vector<renders::VideoFrame> frames;
  for (const physics::RobotState& s : played.report.states) {
    Eigen::VectorXd q = s.q;
    job.model->ClampToLimits(&q);  // limit constraints are soft: a joint may sit a hair past
    frames.push_back({std::move(q), s.X_WR});
  }
  renders::RoutineVideo video;
  video.settings.width = width_;
  video.settings.height = height_;
  video.fps = fps_;
  video.caption = "simulated " + job.title;
  // Danced to music: an MP4 whose sound starts on the first keypose's beat, as `odori play`.
  const bool mp4 = on_music;
  std::optional<renders::Soundtrack> sound;
  if (mp4 && job.music) {
    sound = job.music->sound;
    sound->start = job.keyposes.empty() ? 0.0 : job.keyposes.front().time;
  }
  // The writer wants a file: a private temporary one, read back and removed.
  static std::atomic<int> serial{0};
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("odori-routine-" + std::to_string(::getpid()) + "-" +
                                      std::to_string(serial++) + (mp4 ? ".mp4" : ".webp"));
  {
    ODORI_ASSIGN_OR_RETURN(
        writer, renders::VideoWriter::Open(
                    file, mp4 ? renders::VideoFormat::kMp4 : renders::VideoFormat::kAnimatedWebp,
                    width_, height_, fps_, sound ? &*sound : nullptr));
    ODORI_TRY(renders::RenderVideo(*renders_, job.space, *job.model, frames, video, writer.get()));
  }
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  std::error_code ignored;
  std::filesystem::remove(file, ignored);
  (mp4 ? showing.mp4 : showing.webp) = bytes.str();
  if (showing.webp.empty() && showing.mp4.empty())
    return Error{"routine", "the video came out empty"};
  showing.render_seconds = seconds_since(rendering);
  return showing;
}

}  // namespace odori::service
