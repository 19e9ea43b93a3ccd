#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "common/result.h"
#include "server/service/music_library.h"
#include "sim/robot/keypose.h"
#include "sim/robot/robot_model.h"

namespace odori::renders {
class RenderService;
}

namespace odori::service {

/// A routine as the dashboard shows it: danced in physics and seen moving.
struct RoutineShowing {
  std::string webp;         ///< the simulated robot, an animated WebP (empty: rendering is off)
  std::string mp4{};        ///< ... or, danced to music, an MP4 (H.264, AAC) with it as sound
  std::string report_json;  ///< the playback report: fall, COM and ZMP margins, tracking
  bool fell = false;        ///< the robot fell (or the simulation blew up) ...
  double fall_time = 0.0;   ///< ... this many seconds into the dance
  std::string fall_reason;  ///< "tilt", "height", "contact" or "unstable simulation"
  /// How it fits its rhythm (shown beside human scores, never in fitness): the beat alignment
  /// score against its own keypose times (NaN if none) and the fraction of foot contacts that
  /// slide in Bullet.
  double beat_alignment = 0.0;
  double foot_skating = 0.0;
  double dance_seconds = 0.0;   ///< wall time planning it and dancing it in Bullet ...
  double render_seconds = 0.0;  ///< ... and drawing and encoding its video
};

/// Routines planned, played in Bullet (with balance compensation) and rendered, away from the
/// server's thread so it never waits for physics: dancer threads (one per core but one) dance
/// routines side by side and hand them out, and to a drawer thread that draws and encodes
/// their videos, in the order they were submitted, so what a session is given does not depend
/// on which dance finished first. The next routines are danced while the last is drawn. A routine that
/// fell is drawn only when someone waits for its video. Each routine is shown once and then
/// kept. Without a render service routines are only danced (their reports, no video).
class RoutineShowcase {
 public:
  struct Job {
    std::string key;    ///< what identifies the routine as it is now (space, name, steps)
    std::string title;  ///< the report's and the caption's name for it
    std::string space;
    const robot::RobotModel* model = nullptr;  ///< outlives the showcase, never changed
    std::vector<robot::Keypose> keyposes;
    /// Danced to music (keyposes on these beats, s): its fit is measured on them, and its video
    /// is an MP4 instead of an animated WebP, with `music` as sound from the first keypose on
    /// (silent when the song could not be read).
    std::vector<double> music_beats{};
    std::shared_ptr<const Song> music{};
  };
  using Done = std::function<void(const Result<RoutineShowing>&)>;
  /// What the asker waits for: the dance only (whether it stood, its report; `webp` may still
  /// be empty), or the video too.
  enum class Wanted { kDance, kVideo };
  /// The error message those still waiting hear when the showcase stops.
  static constexpr const char* kStopping = "the server is stopping";

  struct Stats {
    std::uint64_t danced = 0;  ///< routines planned and danced (again, once forgotten)
    std::size_t kept = 0;      ///< results kept for the next asking
    std::size_t kept_bytes = 0;
    double dance_seconds = 0.0;   ///< wall time planning and dancing, over every routine danced
    double render_seconds = 0.0;  ///< and drawing their videos
  };

  /// Keeps what it showed up to `keep_bytes` (videos and reports), forgetting the least
  /// recently asked for first; a forgotten routine is danced again when asked for. `dancers`
  /// threads dance (0: one per core but one, at least one, at most 8).
  RoutineShowcase(renders::RenderService* renders, int width, int height, double fps,
                  std::size_t keep_bytes = std::size_t{256} << 20, int dancers = 0);
  ~RoutineShowcase();
  RoutineShowcase(const RoutineShowcase&) = delete;
  RoutineShowcase& operator=(const RoutineShowcase&) = delete;

  /// `done` runs on one of the showcase's threads (or at once, when what it wants was shown
  /// before): once the routine is danced for kDance, once its video is drawn too for kVideo (at
  /// the same time without rendering, or when dancing it failed).
  void Submit(Job job, Done done, Wanted wanted = Wanted::kVideo);
  [[nodiscard]] Stats stats() const;

 private:
  /// A danced routine on its way to be drawn: the robot's recorded states as video frames.
  struct ToDraw;
  struct Queued;
  struct Danced;
  void Dance();
  /// Hands out the danced routines that are next in submission order. Under the lock.
  void Release(std::vector<std::pair<Result<RoutineShowing>, std::vector<Done>>>* out);
  void Draw();
  /// Plans and dances a job; fills `frames` when there is a video to draw.
  Result<RoutineShowing> DanceOne(const Job& job, ToDraw* frames) const;
  Result<std::string> DrawOne(const ToDraw& draw) const;
  /// Keeps `result` under `key` (drawn: nothing more comes for it) and hands back those
  /// waiting that it satisfies. Under the lock.
  std::vector<Done> Keep(const std::string& key, const Result<RoutineShowing>& result, bool drawn);

  renders::RenderService* renders_;
  int width_, height_;
  double fps_;
  std::size_t keep_bytes_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Queued> queue_;                ///< to dance, in submission order
  std::uint64_t next_submitted_ = 0;        ///< the next job's place in that order ...
  std::uint64_t next_released_ = 0;         ///< ... and the next to be handed out
  std::map<std::uint64_t, Danced> danced_;  ///< danced, waiting for those before it
  /// Held while handing out, so that those waiting hear in submission order too.
  std::mutex release_mutex_;
  std::deque<std::unique_ptr<ToDraw>> drawing_;  ///< danced, to draw
  std::set<std::string> underway_;               ///< keys being danced or drawn
  /// By key, while it is being shown: who waits, for what.
  std::map<std::string, std::vector<std::pair<Wanted, Done>>> waiting_;
  struct Kept {
    Result<RoutineShowing> result;
    bool drawn = false;                       ///< its video is drawn (or there is none to draw)
    std::list<std::string>::iterator recent;  ///< its place in recent_
    std::size_t bytes = 0;
  };
  std::map<std::string, Kept> shown_;
  std::list<std::string> recent_;  ///< keys of shown_, the most recently asked for first
  Stats stats_;
  bool stopping_ = false;
  std::vector<std::thread> dancers_;
  std::thread drawer_;
};

}  // namespace odori::service
