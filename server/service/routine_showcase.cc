#include "server/service/routine_showcase.h"

#include <unistd.h>

#include <algorithm>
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

struct RoutineShowcase::ToDraw {
  std::string key;
  std::string title, space;
  const robot::RobotModel* model = nullptr;
  std::vector<renders::VideoFrame> frames;
  bool on_music = false;                    ///< an MP4, not an animated WebP ...
  std::optional<renders::Soundtrack> sound;  ///< ... with this sound (when the song was read)
  RoutineShowing showing;  ///< what dancing it showed, the video to be added
};

struct RoutineShowcase::Queued {
  std::uint64_t place = 0;  ///< in submission order
  Job job;
};

struct RoutineShowcase::Danced {
  std::string key;
  Result<RoutineShowing> result;
  std::unique_ptr<ToDraw> draw;
};

RoutineShowcase::RoutineShowcase(renders::RenderService* renders, int width, int height, double fps,
                                 std::size_t keep_bytes, int dancers)
    : renders_(renders),
      width_(width),
      height_(height),
      fps_(fps),
      keep_bytes_(keep_bytes),
      drawer_([this] { Draw(); }) {
  // One core is left to drawing (a routine is watchable only once its video is drawn) and to
  // the server's own threads: on two cores, one dancer and the drawer side by side.
  if (dancers <= 0)
    dancers = std::clamp(static_cast<int>(std::thread::hardware_concurrency()) - 1, 1, 8);
  for (int i = 0; i < dancers; ++i) dancers_.emplace_back([this] { Dance(); });
}

RoutineShowcase::~RoutineShowcase() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& dancer : dancers_) dancer.join();
  drawer_.join();
  // Whoever still waits hears that the server stopped.
  const Result<RoutineShowing> stopped = Error{"routine", kStopping};
  for (auto& [key, waiting] : waiting_)
    for (const auto& [wanted, done] : waiting) done(stopped);
}

void RoutineShowcase::Submit(Job job, Done done, Wanted wanted) {
  std::unique_lock lock(mutex_);
  if (auto it = shown_.find(job.key);
      it != shown_.end() && (it->second.drawn || wanted == Wanted::kDance)) {
    recent_.splice(recent_.begin(), recent_, it->second.recent);
    const Result<RoutineShowing> result = it->second.result;
    lock.unlock();
    return done(result);
  }
  waiting_[job.key].emplace_back(wanted, std::move(done));
  // Danced or drawn already: it comes to those waiting when it is done.
  if (!underway_.insert(job.key).second) return;
  queue_.push_back({next_submitted_++, std::move(job)});
  wake_.notify_all();
}

std::vector<RoutineShowcase::Done> RoutineShowcase::Keep(const std::string& key,
                                                         const Result<RoutineShowing>& result,
                                                         bool drawn) {
  const std::size_t bytes =
      result.ok() ? result->webp.size() + result->mp4.size() + result->report_json.size() +
                        result->fall_reason.size()
                  : result.error().message.size();
  if (auto again = shown_.find(key); again != shown_.end()) {
    stats_.kept_bytes -= again->second.bytes;
    recent_.erase(again->second.recent);
    shown_.erase(again);
  }
  recent_.push_front(key);
  shown_.insert_or_assign(key, Kept{result, drawn, recent_.begin(), bytes});
  stats_.kept_bytes += bytes;
  // Forget the least recently asked for, keeping at least the one just shown (one forgotten
  // while it is drawn comes back when drawn).
  while (stats_.kept_bytes > keep_bytes_ && recent_.size() > 1) {
    auto oldest = shown_.find(recent_.back());
    stats_.kept_bytes -= oldest->second.bytes;
    shown_.erase(oldest);
    recent_.pop_back();
  }
  if (drawn) underway_.erase(key);
  // Those it satisfies: everyone once drawn, those waiting for the dance only before.
  std::vector<Done> ready;
  auto waiting = waiting_.find(key);
  if (waiting == waiting_.end()) return ready;
  auto& list = waiting->second;
  for (auto it = list.begin(); it != list.end();) {
    if (drawn || it->first == Wanted::kDance) {
      ready.push_back(std::move(it->second));
      it = list.erase(it);
    } else {
      ++it;
    }
  }
  if (list.empty()) waiting_.erase(waiting);
  return ready;
}

void RoutineShowcase::Dance() {
  for (;;) {
    Queued queued;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      queued = std::move(queue_.front());
      queue_.pop_front();
    }
    auto draw = std::make_unique<ToDraw>();
    Result<RoutineShowing> result = DanceOne(queued.job, draw.get());
    std::vector<std::pair<Result<RoutineShowing>, std::vector<Done>>> out;
    std::lock_guard release(release_mutex_);
    {
      std::lock_guard lock(mutex_);
      ++stats_.danced;
      if (result.ok()) stats_.dance_seconds += result->dance_seconds;
      danced_.emplace(queued.place,
                      Danced{std::move(queued.job.key), std::move(result), std::move(draw)});
      Release(&out);
    }
    for (const auto& [shown, ready] : out)
      for (const Done& done : ready) done(shown);
  }
}

void RoutineShowcase::Release(
    std::vector<std::pair<Result<RoutineShowing>, std::vector<Done>>>* out) {
  for (auto next = danced_.find(next_released_); next != danced_.end();
       next = danced_.find(++next_released_)) {
    Danced d = std::move(next->second);
    danced_.erase(next);
    bool draw = d.result.ok() && renders_;
    if (draw && d.result->fell) {
      // Nobody is shown a routine that fell: it is drawn only for who waits for its video.
      auto waiting = waiting_.find(d.key);
      draw = waiting != waiting_.end() &&
             std::any_of(waiting->second.begin(), waiting->second.end(),
                         [](const auto& w) { return w.first == Wanted::kVideo; });
    }
    std::vector<Done> ready = Keep(d.key, d.result, !draw);
    if (draw) {
      d.draw->key = d.key;
      d.draw->showing = *d.result;
      drawing_.push_back(std::move(d.draw));
      wake_.notify_all();
    } else if (d.result.ok() && renders_) {
      shown_.at(d.key).drawn = false;  // kept undrawn: asking for its video dances it again
    }
    out->emplace_back(std::move(d.result), std::move(ready));
  }
}

void RoutineShowcase::Draw() {
  for (;;) {
    std::unique_ptr<ToDraw> draw;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !drawing_.empty(); });
      if (stopping_) return;
      draw = std::move(drawing_.front());
      drawing_.pop_front();
    }
    const auto started = std::chrono::steady_clock::now();
    Result<std::string> video = DrawOne(*draw);
    Result<RoutineShowing> result = Error{"routine", "not drawn"};
    if (video.ok()) {
      (draw->on_music ? draw->showing.mp4 : draw->showing.webp) = std::move(*video);
      draw->showing.render_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      result = std::move(draw->showing);
    } else {
      result = video.error();
    }
    std::vector<Done> ready;
    {
      std::lock_guard lock(mutex_);
      if (result.ok()) stats_.render_seconds += result->render_seconds;
      ready = Keep(draw->key, result, true);
    }
    for (const Done& done : ready) done(result);
  }
}

RoutineShowcase::Stats RoutineShowcase::stats() const {
  std::lock_guard lock(mutex_);
  Stats s = stats_;
  s.kept = shown_.size();
  return s;
}

Result<RoutineShowing> RoutineShowcase::DanceOne(const Job& job, ToDraw* draw) const {
  const auto started = std::chrono::steady_clock::now();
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
  showing.dance_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (!renders_) return showing;
  draw->title = job.title;
  draw->space = job.space;
  draw->model = job.model;
  draw->on_music = on_music;
  if (on_music && job.music) {
    draw->sound = job.music->sound;
    draw->sound->start = job.keyposes.empty() ? 0.0 : job.keyposes.front().time;
  }
  for (const physics::RobotState& s : played.report.states) {
    Eigen::VectorXd q = s.q;
    job.model->ClampToLimits(&q);  // limit constraints are soft: a joint may sit a hair past
    draw->frames.push_back({std::move(q), s.X_WR});
  }
  return showing;
}

Result<std::string> RoutineShowcase::DrawOne(const ToDraw& draw) const {
  renders::RoutineVideo video;
  video.settings.width = width_;
  video.settings.height = height_;
  video.fps = fps_;
  video.caption = "simulated " + draw.title;
  // Danced to music: an MP4 whose sound starts on the first keypose's beat, as `odori play`.
  const bool mp4 = draw.on_music;
  // The writer wants a file: a private temporary one, read back and removed.
  static std::atomic<int> serial{0};
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("odori-routine-" + std::to_string(::getpid()) + "-" +
                                      std::to_string(serial++) + (mp4 ? ".mp4" : ".webp"));
  {
    ODORI_ASSIGN_OR_RETURN(
        writer, renders::VideoWriter::Open(
                    file, mp4 ? renders::VideoFormat::kMp4 : renders::VideoFormat::kAnimatedWebp,
                    width_, height_, fps_, draw.sound ? &*draw.sound : nullptr));
    ODORI_TRY(
        renders::RenderVideo(*renders_, draw.space, *draw.model, draw.frames, video, writer.get()));
  }
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  std::error_code ignored;
  std::filesystem::remove(file, ignored);
  if (bytes.str().empty()) return Error{"routine", "the video came out empty"};
  return bytes.str();
}

}  // namespace odori::service
