#include "sim/playback/dance_fit.h"

#include <cmath>

#include "common/check.h"

namespace odori::playback {

std::vector<double> TempoBeats(double t0, double end, double bpm) {
  ODORI_CHECK(bpm > 0);
  std::vector<double> beats;
  const double period = 60.0 / bpm;
  for (long k = 0;; ++k) {
    const double t = t0 + period * static_cast<double>(k);
    if (t > end + 1e-9) break;
    beats.push_back(t);
  }
  return beats;
}

DanceFit MeasureDanceFit(const RoutinePlan& plan, const PlaybackReport& report,
                         const std::vector<std::string>& foot_names,
                         std::vector<double> music_beats, std::string beats_from,
                         const DanceFitOptions& options) {
  DanceFit fit;
  fit.beats_from = std::move(beats_from);
  fit.sigma = options.sigma;
  fit.slide_speed = options.slide_speed;
  // Music beats while the routine dances.
  const motion::JointTrajectory& t = plan.trajectory;
  const double begin = t.t0 - 1e-6, end = t.t0 + t.duration() + 1e-6;
  for (double b : music_beats)
    if (b >= begin && b <= end) fit.music_beats.push_back(b);
  fit.kinematic_beats = motion::KinematicBeats(t, options.beats);
  fit.beat_alignment = motion::BeatAlignmentScore(fit.music_beats, fit.kinematic_beats, fit.sigma);

  // The soles Bullet recorded, until the robot fell.
  std::vector<motion::FootTrack> feet(foot_names.size());
  for (std::size_t f = 0; f < feet.size(); ++f) feet[f].name = foot_names[f];
  for (const BalanceSample& s : report.series) {
    if (report.fell && s.time > report.fall_time) break;
    for (std::size_t f = 0; f < feet.size() && f < s.p_WSole.size(); ++f) {
      feet[f].time.push_back(s.time);
      feet[f].p_W.push_back(s.p_WSole[f]);
      feet[f].contact.push_back(f < s.sole_contact.size() && s.sole_contact[f]);
    }
  }
  fit.skating = motion::MeasureFootSkating(feet, fit.slide_speed);
  return fit;
}

}  // namespace odori::playback
