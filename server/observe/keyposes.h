#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/result.h"
#include "server/observe/bvh.h"

namespace odori::observe {

/// Speeds of a point sampled every dt: central differences (one-sided at the ends).
std::vector<double> Speeds(const std::vector<Eigen::Vector3d>& positions, double dt);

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

/// Which joints are the dancer's hands and feet, and the thresholds (file units per second).
struct KeyposeOptions {
  std::vector<std::string> hands = {"LeftHand", "RightHand"};
  std::vector<std::string> feet = {"LeftFoot", "RightFoot"};
  double min_speed = 0.0;  ///< 0: 5% of each sequence's 95th-percentile speed
  double max_speed = 0.0;  ///< 0: 20% of it
  double window = 0.1;     ///< s from a beat
};

/// What keypose detection saw: the keyposes and, per speed sequence (the hands, the feet, then
/// the centre of mass), its speeds and its pause candidates, for reports and timelines.
struct KeyposeDetection {
  std::vector<double> times;  ///< the keyposes: beat times, s
  std::vector<std::string> sequences;
  std::vector<std::vector<double>> speeds;      ///< per sequence, per frame (file units/s)
  std::vector<std::vector<double>> candidates;  ///< per sequence, pause times (s)
};

/// Keyposes of a capture on the given beats: hand speeds relative to the body (root) frame, foot
/// speeds and the centre of mass (approximated by the mean of the joints' positions) in the
/// world. Error naming a hand or foot joint the skeleton lacks.
Result<KeyposeDetection> DetectKeyposes(const BvhMotion& motion, const std::vector<double>& beats,
                                        const KeyposeOptions& options = {});

}  // namespace odori::observe
