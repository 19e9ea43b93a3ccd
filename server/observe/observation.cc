#include "server/observe/observation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "server/observe/leg_retarget.h"

namespace odori::observe {
Result<Observation> Observe(const BvhMotion& motion, const Audio& music,
                            const robot::RobotModel& nao, const robot::CouplingLimits& couplings,
                            const ObserveOptions& options) {
  Observation o;
  o.frame_time = motion.frame_time;
  o.frames = motion.frames.rows();
  ODORI_ASSIGN_OR_RETURN(skeleton, MapSkeleton(motion, options.skeleton_table));
  o.skeleton = skeleton;
  ODORI_ASSIGN_OR_RETURN(beats, TrackBeats(music, options.beats));
  o.beats = std::move(beats);

  KeyposeOptions keypose_options = options.keyposes;
  keypose_options.hands = {skeleton.left_hand, skeleton.right_hand};
  keypose_options.feet = {skeleton.left_foot, skeleton.right_foot};
  ODORI_ASSIGN_OR_RETURN(detection, DetectKeyposes(motion, o.beats.times, keypose_options));
  o.detection = std::move(detection);
  if (o.detection.times.empty()) {
    std::size_t pauses = 0;
    for (const auto& c : o.detection.candidates) pauses += c.size();
    return Error{"keyposes", "none: of " + std::to_string(o.beats.times.size()) + " beats, none " +
                                 "had the centre of mass and two hands or feet pausing on it (" +
                                 std::to_string(pauses) + " pauses in all)"};
  }

  const std::vector<Eigen::VectorXd> retargeted =
      Retarget(motion, skeleton, nao, couplings, &o.retarget);

  // The ground frame (z up) from the skeleton's reference pose, the scale from its rest pose.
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
    // Legs: the modelled feet relative to the hips, seen from the body, soles flat on the floor.
    const Eigen::Matrix3d R_GB = BodyFrame(waist[f], necks[f], thighs[0][f], thighs[1][f]);
    Eigen::Vector3d heading = R_GB.col(0);
    heading.z() = 0.0;
    if (heading.norm() < 1e-9) heading = Eigen::Vector3d::UnitX();  // lying down: any heading
    heading.normalize();
    Eigen::Matrix3d H;
    H.col(0) = heading;
    H.col(1) = Eigen::Vector3d::UnitZ().cross(heading);
    H.col(2) = Eigen::Vector3d::UnitZ();
    DancerFeet dancer;
    dancer.left_ankle = R_GB.transpose() * (model.left[f] - thighs[0][f]);
    dancer.right_ankle = R_GB.transpose() * (model.right[f] - thighs[1][f]);
    dancer.R_body_ground = R_GB.transpose() * H;
    dancer.leg_length = options.dancer_leg_length;
    k.q = retargeted[f];
    k.leg_error = SolveLegs(nao, dancer, &k.q).position_error;
    couplings.Clamp(nao, &k.q);
    nao.ApplyMimic(&k.q);
    o.keyposes.push_back(std::move(k));
  }
  return o;
}

}  // namespace odori::observe
