#pragma once

#include <string>
#include <vector>

#include "common/result.h"
#include "server/space/dance_space.h"
#include "server/space/routine_export.h"
#include "sim/playback/dance_fit.h"
#include "sim/playback/plan_and_play.h"
#include "sim/robot/keypose.h"
#include "sim/robot/robot_model.h"

// A routine as `odori play` dances it, for the commands that play it and the ones that hand it
// to a robot: retimed, planned (compensation, limits), played in Bullet, sampled for export.
// It sits above both server/space and sim/playback so that neither depends on the other.
namespace odori::app {

/// Retiming of a routine's keyposes to music; nothing when neither a tempo nor beats are set.
struct RoutineTiming {
  double bpm = 0;             ///< > 0: keyposes on this tempo
  std::vector<double> beats;  ///< non-empty: keyposes on these beat times (s)
  int beats_per_step = 1;     ///< beats between keyposes
  std::string beats_source;   ///< where the beats came from, for notes
  bool beats_from_music = false;  ///< tracked in the music `beats_source` names (else a file)
};

/// Beat times (s) from a text file: numbers separated by spaces, commas or newlines; '#' starts
/// a comment. Error naming the file and line of a word that is not a number, or a file without
/// beats.
Result<std::vector<double>> ReadBeats(const std::string& path);

/// A routine's keyposes on the robot, retimed as `timing` says. Errors name a missing posture
/// or what retiming refuses (too few beats, a tempo out of range).
Result<std::vector<robot::Keypose>> TimedKeyposes(const space::DanceSpace& space,
                                                  const robot::RobotModel& model,
                                                  const space::Routine& routine,
                                                  const RoutineTiming& timing);

/// Robot-unit values of every space joint (radians; hands 0..1) in a configuration q.
/// Error naming a space joint the robot does not move.
Result<std::vector<double>> SpaceValues(const space::DanceSpace& space,
                                        const robot::RobotModel& model, const Eigen::VectorXd& q);

/// The trajectory sampled every 1/rate s from its start, plus its last sample, as frames of
/// space joint values named after the routine. Precondition: rate > 0.
Result<space::SampledMotion> SampleTrajectory(const space::DanceSpace& space,
                                              const robot::RobotModel& model,
                                              const motion::JointTrajectory& trajectory,
                                              double rate, const std::string& name);

/// Lines for an exported file's header: what was planned, how it was timed and sampled, and
/// what Bullet found (stayed up or fell, the smallest COM and ZMP margins).
std::vector<std::string> PlayedNotes(const space::DanceSpace& space, const space::Routine& routine,
                                     const RoutineTiming& timing, double rate,
                                     const playback::PlayedRoutine& played);

/// How the played routine fits its music: against the beats of `timing` (a file's, or a
/// tempo's from the first keypose), else against its own keypose times; foot skating in Bullet.
playback::DanceFit FitToMusic(const playback::PlayedRoutine& played, const RoutineTiming& timing,
                              const std::vector<robot::Keypose>& keyposes);

/// One line for a terminal: "beat alignment 0.83 (sigma 0.1 s; 12 beats of the tempo, 10
/// kinematic beats); foot skating 1.2% of 2950 contact samples (> 0.02 m/s)".
std::string DanceFitLine(const playback::DanceFit& fit);

/// A length in metres as millimetres with one decimal ("12.3 mm"), "none" if not finite.
std::string Millimetres(double metres);

}  // namespace odori::app
