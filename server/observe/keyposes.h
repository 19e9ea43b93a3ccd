#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/result.h"
#include "server/observe/bvh.h"

namespace odori::observe {

/// Speeds of a point sampled every dt: central differences (one-sided at the ends).
std::vector<double> Speeds(const std::vector<Eigen::Vector3d>& positions, double dt);

/// How fast a point usually moves: the 95th percentile of its speeds (0 for none). Pause
/// thresholds are shares of it, so that one fast flourish does not hide the slower motion between
/// other pauses.
double TypicalSpeed(std::vector<double> speeds);

/// Brief pauses in one speed sequence (second paper, V-A-1): frames that are local minima below
/// `min_speed`, where two consecutive ones must have a local maximum above `max_speed` between
/// them (otherwise only the slower of the two stays a candidate).
std::vector<Eigen::Index> PauseCandidates(const std::vector<double>& speed, double min_speed,
                                          double max_speed);

/// V-A-3: each sequence's candidates move to the nearest beat within `window` s, or are dropped.
/// A beat is a keypose when the centre of mass has a candidate there and at least two of the
/// end effectors (hands and feet) do.
std::vector<double> CombineWithBeats(const std::vector<std::vector<double>>& effectors,
                                     const std::vector<double>& com,
                                     const std::vector<double>& beats, double window);

/// A stretch of time (s) when the whole body holds still: every speed sequence under its
/// minimum-speed threshold throughout.
struct Hold {
  double from = 0.0, to = 0.0;
};

/// A part of the body for the centre of mass: its mass, a share of the body's, sits halfway
/// between two joints (the same joint twice for a point).
struct BodySegment {
  std::string from, to;
  double mass_share = 0.0;
};

/// Which joints are the dancer's hands and feet, and the thresholds (file units per second).
struct KeyposeOptions {
  std::vector<std::string> hands = {"LeftHand", "RightHand"};
  std::vector<std::string> feet = {"LeftFoot", "RightFoot"};
  /// The centre of mass from these segments; empty: the mean of every joint's position (which
  /// finger chains, when the capture has them, pull towards the hands).
  std::vector<BodySegment> body;
  double min_speed = 0.0;  ///< 0: `min_share` of each sequence's typical speed
  double max_speed = 0.0;  ///< 0: `max_share` of it
  /// A pause is slower than this share of the part's typical speed (a dancer who never quite
  /// stops still has brief pauses) ...
  double min_share = 0.2;
  double max_share = 0.25;  ///< ... with a peak faster than this share since the last one
  double window = 0.1;      ///< s from a beat
  double min_hold = 0.4;    ///< s: the shortest stillness of the whole body that is a hold
};

/// What keypose detection saw: the keyposes and, per speed sequence (the hands, the feet, then
/// the centre of mass), its speeds and its pause candidates, and the whole body's holds, for
/// reports and timelines.
struct KeyposeDetection {
  std::vector<double> times;  ///< the keyposes: beat times, s
  std::vector<std::string> sequences;
  std::vector<std::vector<double>> speeds;      ///< per sequence, per frame (file units/s)
  std::vector<std::vector<double>> candidates;  ///< per sequence, pause times (s)
  std::vector<Hold> holds;
  double window = 0.1;  ///< s: the options' window
};

/// The keyposes on the given beats: those of V-A-3 (CombineWithBeats on the candidates) and
/// every beat inside a hold, which a long stillness of the whole body is however its parts'
/// slowest moments scatter through it. In time order, each beat once.
std::vector<double> KeyposesOnBeats(const KeyposeDetection& detection,
                                    const std::vector<double>& beats);

/// Keyposes of a capture on the given beats (KeyposesOnBeats): hand speeds relative to the body
/// (root) frame, foot speeds and the centre of mass in the world. A sequence that hardly moves
/// (a planted foot) takes its thresholds from a tenth of the fastest sequence's typical speed
/// rather than from its own jitter. Error naming a hand, foot or body segment joint the skeleton
/// lacks.
Result<KeyposeDetection> DetectKeyposes(const BvhMotion& motion, const std::vector<double>& beats,
                                        const KeyposeOptions& options = {});

}  // namespace odori::observe
