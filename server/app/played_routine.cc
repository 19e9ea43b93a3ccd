#include "server/app/played_routine.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/file_io.h"
#include "common/text.h"
#include "server/space/robot_pose.h"
#include "sim/motion/retime.h"

namespace odori::app {

Result<std::vector<double>> ReadBeats(const std::string& path) {
  ODORI_ASSIGN_OR_RETURN(text, ReadTextFile(path, "beats file"));
  std::vector<double> beats;
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    line = line.substr(0, line.find('#'));
    for (char& c : line)
      if (c == ',') c = ' ';
    std::istringstream words(line);
    std::string word;
    while (words >> word) {
      std::size_t used = 0;
      double t = 0;
      try {
        t = std::stod(word, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != word.size())
        return Fail(path + ":" + std::to_string(number), "'" + word + "' is not a time in seconds");
      beats.push_back(t);
    }
  }
  if (beats.empty()) return Fail(path, "has no beat times");
  return beats;
}

Result<std::vector<robot::Keypose>> TimedKeyposes(const space::DanceSpace& space,
                                                  const robot::RobotModel& model,
                                                  const space::Routine& routine,
                                                  const RoutineTiming& timing) {
  ODORI_ASSIGN_OR_RETURN(keyposes, space::RoutineKeyposes(space, model, routine));
  std::vector<double> times;
  for (const robot::Keypose& k : keyposes) times.push_back(k.time);
  Result<std::vector<double>> retimed = times;
  if (timing.bpm > 0) retimed = motion::RetimeToTempo(times, timing.bpm, timing.beats_per_step);
  if (!timing.beats.empty()) {
    retimed = motion::RetimeToBeats(times, timing.beats, timing.beats_per_step);
    // Name where the beats came from: a beats file, or those tracked in the music.
    if (!retimed.ok() && !timing.beats_source.empty()) {
      const Error& e = retimed.error();
      return Error{(timing.beats_from_music ? "beats tracked in the music " : "beats file ") +
                       timing.beats_source,
                   (e.where == "beats" ? "" : e.where + ": ") + e.message};
    }
  }
  if (!retimed.ok()) return retimed.error();
  for (std::size_t k = 0; k < keyposes.size(); ++k) keyposes[k].time = (*retimed)[k];
  return keyposes;
}

Result<std::vector<double>> SpaceValues(const space::DanceSpace& space,
                                        const robot::RobotModel& model, const Eigen::VectorXd& q) {
  std::vector<double> values;
  values.reserve(space.joints().size());
  for (const space::JointDomain& k : space.joints()) {
    auto index = model.FindPosition(k.name);
    if (!index)
      return Fail("space '" + space.name() + "'",
                  "joint '" + k.name + "' is not a movable joint of robot '" + model.name() + "'");
    values.push_back(q[*index]);
  }
  return values;
}

Result<space::SampledMotion> SampleTrajectory(const space::DanceSpace& space,
                                              const robot::RobotModel& model,
                                              const motion::JointTrajectory& trajectory,
                                              double rate, const std::string& name) {
  space::SampledMotion m;
  m.name = name;
  const double end = trajectory.t0 + trajectory.duration();
  Eigen::VectorXd q, v;
  // Every 1/rate s, then the last sample unless the grid already ends on it.
  for (long k = 0;; ++k) {
    double t = trajectory.t0 + static_cast<double>(k) / rate;
    if (t > end - 1e-9) {
      if (!m.times.empty() && m.times.back() >= end - 1e-9) break;
      t = end;
    }
    trajectory.Sample(t, &q, &v);
    ODORI_ASSIGN_OR_RETURN(values, SpaceValues(space, model, q));
    m.times.push_back(t);
    m.values.push_back(std::move(values));
    if (t >= end) break;
  }
  return m;
}

playback::DanceFit FitToMusic(const playback::PlayedRoutine& played, const RoutineTiming& timing,
                              const std::vector<robot::Keypose>& keyposes) {
  std::vector<double> beats = timing.beats;
  std::string from = timing.beats_from_music ? "music" : "beats";
  const motion::JointTrajectory& t = played.plan.trajectory;
  if (beats.empty() && timing.bpm > 0) {
    beats = playback::TempoBeats(t.t0, t.t0 + t.duration(), timing.bpm);
    from = "tempo";
  }
  if (beats.empty()) {
    for (const robot::Keypose& k : keyposes) beats.push_back(k.time);
    from = "steps";
  }
  std::vector<std::string> feet;
  for (const balance::Foot& f : played.feet) feet.push_back(f.sole_name);
  return playback::MeasureDanceFit(played.plan, played.report, feet, std::move(beats), from);
}

std::string DanceFitLine(const playback::DanceFit& fit) {
  const char* of = fit.beats_from == "beats"   ? "beats of the beats file"
                   : fit.beats_from == "music" ? "beats of the music"
                   : fit.beats_from == "tempo" ? "beats of the tempo"
                                               : "keypose times as beats (no music given)";
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "beat alignment %s (sigma %s s; %zu %s, %zu kinematic beats); foot skating "
                "%s%% of %ld contact samples (> %s m/s)",
                std::isfinite(fit.beat_alignment)
                    ? FormatNumber(std::round(fit.beat_alignment * 1000) / 1000).c_str()
                    : "none",
                FormatNumber(fit.sigma).c_str(), fit.music_beats.size(), of,
                fit.kinematic_beats.size(),
                FormatNumber(std::round(fit.skating.fraction * 1000) / 10).c_str(),
                fit.skating.contact_samples, FormatNumber(fit.slide_speed).c_str());
  return buf;
}

std::string Millimetres(double metres) {
  // + 0.0: a margin that rounds to zero from below prints "0", not "-0".
  return std::isfinite(metres) ? FormatNumber(std::round(metres * 10000.0) / 10.0 + 0.0) + " mm"
                               : "none";
}

std::vector<std::string> PlayedNotes(const space::DanceSpace& space, const space::Routine& routine,
                                     const RoutineTiming& timing, double rate,
                                     const playback::PlayedRoutine& played) {
  std::vector<std::string> notes;
  std::string timed = "its own timing";
  if (timing.bpm > 0) timed = FormatNumber(timing.bpm) + " BPM";
  if (!timing.beats.empty())
    timed = "the beats of " + (timing.beats_source.empty() ? "a file" : timing.beats_source);
  notes.push_back("odori routine '" + routine.name + "' of space '" + space.name() +
                  "' as odori play dances it: keyposes with static (COM) and dynamic (ZMP) "
                  "compensation, under the joint limits, on " +
                  timed + ", sampled at " + FormatNumber(rate) + " Hz");
  const playback::PlaybackReport& p = played.report;
  std::string outcome = "stayed up";
  if (p.exploded) outcome = "the simulation blew up at " + FormatNumber(p.explode_time) + " s";
  if (p.fell) outcome = "FELL at " + FormatNumber(p.fall_time) + " s (" + p.fall_reason + ")";
  notes.push_back("Bullet playback: " + outcome + "; min COM margin " +
                  Millimetres(p.min_com_margin) + " at " + FormatNumber(p.min_com_margin_time) +
                  " s, min ZMP margin " + Millimetres(p.min_zmp_margin) + " at " +
                  FormatNumber(p.min_zmp_margin_time) + " s; planned min ZMP margin " +
                  Millimetres(played.plan.planned_min_zmp_margin));
  return notes;
}

}  // namespace odori::app
