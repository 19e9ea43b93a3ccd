#include "server/observe/observation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>

#include "server/observe/leg_retarget.h"

namespace odori::observe {
namespace {

// The dancer's centre of mass from the mapped bones: adult mass shares (de Leva 1996), each
// segment's mass at the middle of its bone, a hand's and a foot's at its joint, the head's at
// the head joint.
std::vector<BodySegment> HumanBody(const SkeletonMap& s) {
  return {{s.hips, s.neck, 0.4346},
          {s.head, s.head, 0.0694},
          {s.left_upper_arm, s.left_forearm, 0.0271},
          {s.right_upper_arm, s.right_forearm, 0.0271},
          {s.left_forearm, s.left_hand, 0.0162},
          {s.right_forearm, s.right_hand, 0.0162},
          {s.left_hand, s.left_hand, 0.0061},
          {s.right_hand, s.right_hand, 0.0061},
          {s.left_thigh, s.left_shin, 0.1416},
          {s.right_thigh, s.right_shin, 0.1416},
          {s.left_shin, s.left_foot, 0.0433},
          {s.right_shin, s.right_foot, 0.0433},
          {s.left_foot, s.left_foot, 0.0137},
          {s.right_foot, s.right_foot, 0.0137}};
}

// The floor under the ankles: the height the lower ankle is at or below one frame in twenty.
double Floor(const std::vector<Eigen::Vector3d>& left, const std::vector<Eigen::Vector3d>& right) {
  std::vector<double> lower;
  for (std::size_t f = 0; f < left.size() && f < right.size(); ++f)
    lower.push_back(std::min(left[f].z(), right[f].z()));
  if (lower.empty()) return 0.0;
  const auto at = static_cast<std::ptrdiff_t>(0.05 * static_cast<double>(lower.size() - 1));
  std::nth_element(lower.begin(), lower.begin() + at, lower.end());
  return lower[static_cast<std::size_t>(at)];
}

// "none: ..." naming what the chosen rhythm lacked.
Error NoKeypose(const Observation& o) {
  std::size_t pauses = 0;
  for (const auto& c : o.detection.candidates) pauses += c.size();
  return Error{"keyposes", "none: of " + std::to_string(o.beats.times.size()) + " " +
                               RhythmSourceName(o.rhythm.source) + " beats, none " +
                               "had the centre of mass and two hands or feet pausing on it (" +
                               std::to_string(pauses) + " pauses in all)"};
}

Result<Observation> ObserveWith(const BvhMotion& motion, const Audio* music,
                                const robot::RobotModel& nao,
                                const robot::CouplingLimits& couplings,
                                const ObserveOptions& options) {
  Observation o;
  o.frame_time = motion.frame_time;
  o.frames = motion.frames.rows();
  ODORI_ASSIGN_OR_RETURN(skeleton, MapSkeleton(motion, options.skeleton_table));
  o.skeleton = skeleton;
  std::optional<Beats> music_beats;
  if (music) {
    ODORI_ASSIGN_OR_RETURN(beats, TrackBeats(*music, options.beats));
    music_beats = std::move(beats);
  }

  // The pauses, then the rhythm they go on: the music's, or the motion's own.
  KeyposeOptions keypose_options = options.keyposes;
  keypose_options.hands = {skeleton.left_hand, skeleton.right_hand};
  keypose_options.feet = {skeleton.left_foot, skeleton.right_foot};
  keypose_options.body = HumanBody(skeleton);
  ODORI_ASSIGN_OR_RETURN(detection, DetectKeyposes(motion, {}, keypose_options));
  o.detection = std::move(detection);
  RhythmOptions rhythm_options = options.rhythm;
  rhythm_options.window = keypose_options.window;
  ODORI_ASSIGN_OR_RETURN(
      rhythm, ChooseRhythm(o.detection, o.frame_time, music_beats ? &*music_beats : nullptr,
                           rhythm_options));
  o.rhythm = std::move(rhythm);
  o.beats = o.rhythm.beats();
  o.detection.times = o.rhythm.keyposes;
  if (o.detection.times.empty()) return NoKeypose(o);

  const std::vector<Eigen::VectorXd> retargeted =
      Retarget(motion, skeleton, nao, couplings, &o.retarget);

  // The ground frame (z up) from the skeleton's reference pose, the scale from the rest pose's
  // bone lengths.
  const int hips = motion.Find(skeleton.hips), neck = motion.Find(skeleton.neck);
  const int thigh[2] = {motion.Find(skeleton.left_thigh), motion.Find(skeleton.right_thigh)};
  const int shin[2] = {motion.Find(skeleton.left_shin), motion.Find(skeleton.right_shin)};
  const int foot[2] = {motion.Find(skeleton.left_foot), motion.Find(skeleton.right_foot)};
  const Eigen::Matrix3d R_WG = GroundFrame(motion, skeleton);
  const auto rest = RestPoses(motion);
  auto rest_at = [&](int j) { return rest[static_cast<std::size_t>(j)].translation(); };
  const double rest_leg = (rest_at(shin[0]) - rest_at(thigh[0])).norm() +
                          (rest_at(foot[0]) - rest_at(shin[0])).norm();
  if (!(rest_leg > 0)) return Error{"skeleton", "the left leg has no length at rest"};
  const double scale = options.dancer_leg_length / rest_leg;

  const auto n = static_cast<std::size_t>(o.frames);
  std::vector<Eigen::Vector3d> feet[2], thighs[2], waist(n), necks(n);
  for (auto* v : {&feet[0], &feet[1], &thighs[0], &thighs[1]}) v->resize(n);
  for (std::size_t f = 0; f < n; ++f) {
    const auto poses = JointPoses(motion, static_cast<Eigen::Index>(f));
    auto at = [&](int j) -> Eigen::Vector3d {
      return scale * (R_WG.transpose() * poses[static_cast<std::size_t>(j)].translation());
    };
    for (int s = 0; s < 2; ++s) {
      feet[s][f] = at(foot[s]);
      thighs[s][f] = at(thigh[s]);
    }
    waist[f] = at(hips);
    necks[f] = at(neck);
  }
  o.leg_tasks = RecognizeLegTasks(feet[0], feet[1], waist, o.frame_time, options.legs);
  const FootPaths model = ModelFootPaths(o.leg_tasks, feet[0], feet[1], o.frame_time);
  Stance stance(Floor(feet[0], feet[1]), options.dancer_leg_length, options.stance);

  for (double t : o.detection.times) {
    ObservedKeypose k;
    k.time = t;
    const auto beat = std::min_element(o.beats.times.begin(), o.beats.times.end(),
                                       [t](double a, double b) {
                                         return std::abs(a - t) < std::abs(b - t);
                                       });
    k.beat = static_cast<int>(beat - o.beats.times.begin());
    k.frame = std::clamp<Eigen::Index>(std::lround(t / o.frame_time), 0, o.frames - 1);
    const auto f = static_cast<std::size_t>(k.frame);
    for (std::size_t i = 0; i < o.leg_tasks.size(); ++i)
      if (o.leg_tasks[i].t0 <= t + 1e-9) k.leg_task = i;
    // Legs: the modelled feet relative to the hips, seen from the body, soles flat on one
    // floor, in a stance NAO can hold.
    const Eigen::Matrix3d R_GB =
        LimitTilt(BodyFrame(waist[f], necks[f], thighs[0][f], thighs[1][f]), options.stance.tilt);
    Eigen::Vector3d heading = R_GB.col(0);
    heading.z() = 0.0;
    if (heading.norm() < 1e-9) heading = Eigen::Vector3d::UnitX();  // lying down: any heading
    heading.normalize();
    Eigen::Matrix3d H;
    H.col(0) = heading;
    H.col(1) = Eigen::Vector3d::UnitZ().cross(heading);
    H.col(2) = Eigen::Vector3d::UnitZ();
    const DancerFeet dancer =
        stance.Place(t, thighs[0][f], thighs[1][f], model.left[f], model.right[f], R_GB, H);
    k.q = retargeted[f];
    k.leg_error = StandLegs(nao, couplings, dancer, &k.q).position_error;
    o.keyposes.push_back(std::move(k));
  }
  return o;
}

}  // namespace

Result<Observation> Observe(const BvhMotion& motion, const Audio& music,
                            const robot::RobotModel& nao, const robot::CouplingLimits& couplings,
                            const ObserveOptions& options) {
  return ObserveWith(motion, &music, nao, couplings, options);
}

Result<Observation> Observe(const BvhMotion& motion, const robot::RobotModel& nao,
                            const robot::CouplingLimits& couplings, const ObserveOptions& options) {
  return ObserveWith(motion, nullptr, nao, couplings, options);
}

}  // namespace odori::observe
