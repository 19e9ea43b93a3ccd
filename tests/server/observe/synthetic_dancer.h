#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace odori::observe::testing {

/// A dancer to watch: everything holds still for 0.15 s around each pause time and moves
/// smoothly in between; one move between two pauses is a left step, another a squat.
struct DancerScript {
  std::vector<double> pauses;  ///< s, increasing
  double seconds = 0.0;
  double fps = 120.0;
  int step_after = -1;   ///< the left step goes from pause k (from 1) to the next (-1: none)
  int squat_after = -1;  ///< the squat goes from pause k (from 1) to the next (-1: none)
  double stride = 40.0;  ///< cm, the step's length
  double depth = 15.0;   ///< cm, how far the waist goes down in the squat
};

/// Where the script is at time t: k while holding at pause k (counted from 1), a smoothstep from
/// k to k + 1 while moving from pause k to the next (0 before the first).
inline double DancerPhase(const DancerScript& d, double t) {
  double previous_end = 0.0;
  for (std::size_t k = 0; k < d.pauses.size(); ++k) {
    const double start = d.pauses[k] - 0.075, end = d.pauses[k] + 0.075;
    if (t < start) {
      const double u = std::clamp((t - previous_end) / (start - previous_end), 0.0, 1.0);
      return static_cast<double>(k) + u * u * (3 - 2 * u);
    }
    if (t <= end) return static_cast<double>(k + 1);
    previous_end = end;
  }
  const double u = std::clamp((t - previous_end) / std::max(d.seconds - previous_end, 1e-9), 0.0,
                              1.0);
  return static_cast<double>(d.pauses.size()) + u * u * (3 - 2 * u);
}

/// The dancer's skeleton as a BVH HIERARCHY section, open for MOTION: CMU names (Hips, Spine,
/// Neck, Head, LeftArm, LeftForeArm, LeftHand, LeftUpLeg, LeftLeg, LeftFoot and the right side),
/// y up, facing +z, centimetres, arms of 25 + 22 cm along x, legs of 40 + 40 cm. 51 channels a
/// frame: the hips' position and rotation, then three rotations (Z, X, Y) per joint in the order
/// Spine, Neck, Head, the left arm's three, the right arm's, the left leg's, the right leg's.
inline std::string DancerHierarchy() {
  constexpr double kLeg = 40.0;
  std::ostringstream b;
  auto joint = [](const std::string& name, double x, double y, const std::string& body) {
    return "JOINT " + name + "\n{\nOFFSET " + std::to_string(x) + " " + std::to_string(y) +
           " 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n" + body + "}\n";
  };
  auto end = [](double x, double y) {
    return "End Site\n{\nOFFSET " + std::to_string(x) + " " + std::to_string(y) + " 0\n}\n";
  };
  b << "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition "
       "Zrotation Xrotation Yrotation\n";
  b << joint("Spine", 0, 10,
             joint("Neck", 0, 40, joint("Head", 0, 10, end(0, 10))) +
                 joint("LeftArm", 15, 40,
                       joint("LeftForeArm", 25, 0, joint("LeftHand", 22, 0, end(8, 0)))) +
                 joint("RightArm", -15, 40,
                       joint("RightForeArm", -25, 0, joint("RightHand", -22, 0, end(-8, 0)))));
  for (const auto& [side, s] : {std::pair<std::string, double>{"Left", 1}, {"Right", -1}})
    b << joint(side + "UpLeg", 9 * s, 0,
               joint(side + "Leg", 0, -kLeg, joint(side + "Foot", 0, -kLeg, end(0, -5))));
  b << "}\n";
  return b.str();
}

/// The script as BVH on DancerHierarchy's skeleton. The arms swing, the head turns and nods; in
/// the step the hips travel half the stride and the legs tilt so that the right foot stays where
/// it is and the left one lands a stride ahead; in the squat the knees bend with the feet
/// planted.
inline std::string DancerBvh(const DancerScript& d) {
  constexpr double kLeg = 40.0, kDeg = 180.0 / std::numbers::pi;
  std::ostringstream b;
  b << DancerHierarchy();
  const int frames = static_cast<int>(std::lround(d.seconds * d.fps)) + 1;
  b.precision(9);
  b << "MOTION\nFrames: " << frames << "\nFrame Time: " << 1.0 / d.fps << "\n";
  for (int f = 0; f < frames; ++f) {
    const double s = DancerPhase(d, f / d.fps);
    const int k = static_cast<int>(std::floor(s));
    const double u = s - k;  // progress of the current move, 0 when holding
    // The step: hips forward by half the stride; the legs from the hips to feet that stay
    // (right) or travel the whole stride (left).
    double hips_forward = 0.0, left_foot = 0.0, right_foot = 0.0;
    if (d.step_after >= 0) {
      const double progress = k > d.step_after ? 1.0 : (k == d.step_after ? u : 0.0);
      hips_forward = 0.5 * d.stride * progress;
      left_foot = d.stride * progress;
    }
    const double left_tilt = std::asin((hips_forward - left_foot) / (2 * kLeg));
    const double right_tilt = std::asin((hips_forward - right_foot) / (2 * kLeg));
    double drop = (2 * kLeg) * (1 - std::cos(left_tilt));
    // The squat: the thigh leans forward by b and the shin back by b, so the foot stays under
    // the hip and the waist drops 2 L (1 - cos b).
    double bend = 0.0;
    if (d.squat_after >= 0 && k == d.squat_after) {
      const double down = d.depth * std::sin(std::numbers::pi * u);
      bend = std::acos(1 - down / (2 * kLeg));
      drop += down;
    }
    const double swing = 35 * std::cos(std::numbers::pi * s);
    b << "0 " << (2 * kLeg + 5 - drop) << ' ' << hips_forward << " 0 0 0";
    b << "  0 0 0";                                                          // Spine
    b << "  0 0 " << 30 * std::sin(std::numbers::pi * s / 2);                // Neck turns
    b << "  0 " << 10 + 10 * std::cos(std::numbers::pi * s) << " 0";         // Head nods
    b << "  " << -40 + swing << " 0 0  " << 0.5 * swing << " 0 0  0 0 0";    // left arm
    b << "  " << 40 - swing << " 0 0  " << -0.5 * swing << " 0 0  0 0 0";    // right arm
    for (double tilt : {left_tilt, right_tilt})                              // thigh, shin, foot
      b << "  0 " << (tilt - bend) * kDeg << " 0  0 " << 2 * bend * kDeg << " 0  0 0 0";
    b << "\n";
  }
  return b.str();
}

/// Pauses every `60 / bpm` s from `first` to the end of `seconds`: a dancer on a tempo.
inline DancerScript OnTempo(double bpm, double seconds, double first = 1.0) {
  DancerScript d;
  d.seconds = seconds;
  for (double t = first; t < seconds - 0.3; t += 60.0 / bpm) d.pauses.push_back(t);
  return d;
}

/// A dancer who never slows down, as BVH on DancerHierarchy's skeleton: the hips glide round a
/// circle of 30 cm at a steady speed, both arms sweep round the shoulders about the vertical in
/// step (so that the centre of mass glides with the hips), legs and head held. Every part moves
/// at a constant speed.
inline std::string RestlessDancerBvh(double seconds, double fps) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  std::ostringstream b;
  b << DancerHierarchy();
  const int frames = static_cast<int>(std::lround(seconds * fps)) + 1;
  b.precision(9);
  b << "MOTION\nFrames: " << frames << "\nFrame Time: " << 1.0 / fps << "\n";
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps, glide = 1.3 * t, sweep = 2.1 * t * kDeg;
    b << 30 * std::cos(glide) << ' ' << 85 << ' ' << 30 * std::sin(glide) << " 0 0 0";
    b << "  0 0 0  0 0 0  0 0 0";                     // spine, neck, head
    b << "  0 0 " << sweep << "  0 0 0  0 0 0";       // left arm
    b << "  0 0 " << sweep << "  0 0 0  0 0 0";       // right arm
    b << "  0 0 0  0 0 0  0 0 0  0 0 0  0 0 0  0 0 0\n";  // legs
  }
  return b.str();
}

}  // namespace odori::observe::testing
