#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/result.h"
#include "sim/robot/keypose.h"
#include "sim/robot/robot_model.h"

namespace odori::renders {
class RenderService;
}

namespace odori::service {

/// A routine as the dashboard shows it: danced in physics and seen moving.
struct RoutineShowing {
  std::string webp;         ///< the simulated robot, an animated WebP (empty: rendering is off)
  std::string report_json;  ///< the playback report: fall, COM and ZMP margins, tracking
  bool fell = false;        ///< the robot fell (or the simulation blew up) ...
  double fall_time = 0.0;   ///< ... this many seconds into the dance
  std::string fall_reason;  ///< "tilt", "height", "contact" or "unstable simulation"
};

/// Routines planned, played in Bullet (with balance compensation) and rendered, on a thread of
/// its own so the server never waits for physics; each routine is shown once and then kept.
/// Without a render service routines are only danced (their reports, no video).
class RoutineShowcase {
 public:
  struct Job {
    std::string key;    ///< what identifies the routine as it is now (space, name, steps)
    std::string title;  ///< the report's and the caption's name for it
    std::string space;
    const robot::RobotModel* model = nullptr;  ///< outlives the showcase, never changed
    std::vector<robot::Keypose> keyposes;
  };
  using Done = std::function<void(const Result<RoutineShowing>&)>;
  /// The error message those still waiting hear when the showcase stops.
  static constexpr const char* kStopping = "the server is stopping";

  RoutineShowcase(renders::RenderService* renders, int width, int height, double fps);
  ~RoutineShowcase();
  RoutineShowcase(const RoutineShowcase&) = delete;
  RoutineShowcase& operator=(const RoutineShowcase&) = delete;

  /// `done` runs on the showcase's thread (or at once, when the routine was shown before).
  void Submit(Job job, Done done);

 private:
  void Work();
  Result<RoutineShowing> Show(const Job& job) const;

  renders::RenderService* renders_;
  int width_, height_;
  double fps_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job> queue_;
  std::map<std::string, std::vector<Done>> waiting_;  ///< by key, while it is being shown
  std::map<std::string, Result<RoutineShowing>> shown_;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace odori::service
