#include "sim/playback/playback.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "sim/robot/kinematics.h"

namespace odori::playback {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Contact forces summed over one record period, for a steadier ZMP than one step's impulses.
struct ContactWindow {
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  double force = 0.0;
  std::vector<Eigen::Vector2d> support;
  void Clear() {
    weighted.setZero();
    force = 0.0;
    support.clear();
  }
};

}  // namespace

Result<PlaybackReport> Play(const robot::RobotModel& model, const std::vector<balance::Foot>& feet,
                            const motion::JointTrajectory& trajectory,
                            const PlaybackOptions& options) {
  if (trajectory.samples() == 0) return Error{"trajectory", "is empty"};
  if (trajectory.q.rows() != model.num_positions())
    return Error{"trajectory", "has " + std::to_string(trajectory.q.rows()) + " joints, robot " +
                                   model.name() + " has " + std::to_string(model.num_positions())};
  if (!trajectory.q.allFinite()) return Error{"trajectory", "has values that are not finite"};
  if (!(options.record_period >= options.physics.time_step))
    return Error{"playback.record_period", "must be at least one physics step"};
  if (options.record_states && !(options.state_period >= options.physics.time_step))
    return Error{"playback.state_period", "must be at least one physics step"};
  if (!(options.tail >= 0) || !(options.after_fall >= 0))
    return Error{"playback", "tail and after_fall must be >= 0 s"};

  robot::KinematicsData data(model);
  const Eigen::VectorXd q0 = trajectory.q.col(0);
  const balance::Stance stance = balance::PlaceOnGround(model, feet, q0, &data);
  ODORI_ASSIGN_OR_RETURN(world,
                         physics::PhysicsWorld::Create(model, options.physics, q0, stance.X_WR));

  std::vector<bool> is_foot(model.links().size(), false);
  for (const balance::Foot& f : feet) is_foot[f.foot_link] = true;

  PlaybackReport report;
  report.min_com_margin = report.min_zmp_margin = kInf;
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(model.num_positions());
  physics::RobotState state;
  world->ReadState(&state);
  const double start_height = state.X_WR.translation().z();

  const double dt = options.physics.time_step;
  const double duration = trajectory.duration() + options.tail;
  const auto total_steps = static_cast<long>(std::ceil(duration / dt - 1e-9));
  const long record_every = std::max(1L, std::lround(options.record_period / dt));
  // States (video frames) are thinned on their own grid; balance is sampled finer whatever it is.
  const long state_every = std::max(1L, std::lround(options.state_period / dt));
  long stop_at = total_steps;

  Eigen::VectorXd target_q, target_qd;
  ContactWindow window;
  std::vector<bool> foot_touched(feet.size(), false);
  double window_tracking = 0.0;
  const auto wall_start = std::chrono::steady_clock::now();
  for (long step = 1; step <= stop_at; ++step) {
    const double t = static_cast<double>(step) * dt;
    trajectory.Sample(trajectory.t0 + t, &target_q, &target_qd);
    world->SetJointTargets(target_q, target_qd);
    if (!world->Step()) {
      report.exploded = true;
      report.explode_time = t;
      break;
    }
    report.steps = step;
    world->ReadState(&state);

    // Contacts: support points and pressure from the feet; anything else on the ground is a fall.
    for (const physics::GroundContact& c : world->contacts()) {
      if (!is_foot[c.link]) {
        if (!report.fell && c.normal_force > 0) {
          report.fell = true;
          report.fall_time = t;
          report.fall_reason = "contact";
          report.touching = model.links()[c.link].name;
        }
        continue;
      }
      for (std::size_t f = 0; f < feet.size(); ++f)
        if (c.link == feet[f].foot_link && c.normal_force > 0) foot_touched[f] = true;
      window.weighted += c.normal_force * c.p_W.head<2>();
      window.force += c.normal_force;
      if (c.normal_force >= options.min_support_force) window.support.push_back(c.p_W.head<2>());
    }
    if (!report.fell) {
      for (int i = 0; i < model.num_positions(); ++i) {
        if (!world->simulated(i)) continue;
        const double error = std::abs(state.q[i] - target_q[i]);
        window_tracking = std::max(window_tracking, error);
        if (error > report.max_tracking_error) {
          report.max_tracking_error = error;
          report.max_tracking_time = t;
          report.max_tracking_joint = model.joints()[model.position_joints()[i]].name;
        }
      }
      peak = peak.cwiseMax(world->joint_torques());
      const double tilt = std::acos(std::clamp(state.X_WR.linear()(2, 2), -1.0, 1.0));
      const char* reason = nullptr;
      if (tilt > options.fall.max_tilt) reason = "tilt";
      if (state.X_WR.translation().z() < options.fall.min_height_fraction * start_height)
        reason = "height";
      if (reason) {
        report.fell = true;
        report.fall_time = t;
        report.fall_reason = reason;
      }
      if (report.fell) {
        for (int f : stance.support) {
          bool touching = false;
          for (const physics::GroundContact& c : world->contacts())
            touching = touching || (c.link == feet[f].foot_link && c.normal_force > 0);
          if (!touching) report.feet_lost.push_back(feet[f].sole_name);
        }
        stop_at = std::min(stop_at, step + static_cast<long>(std::lround(options.after_fall / dt)));
      }
    }

    if (step % record_every == 0) {
      BalanceSample s;
      s.time = t;
      s.com = state.p_WCom.head<2>();
      const balance::Polygon polygon = balance::ConvexHull(window.support);
      s.com_margin = balance::SignedMargin(polygon, s.com);
      s.zmp = window.force > 0 ? Eigen::Vector2d(window.weighted / window.force) : s.com;
      s.zmp_margin = window.force > 0 ? balance::SignedMargin(polygon, s.zmp) : -kInf;
      s.tracking_error = window_tracking;
      // Where the soles are, for foot skating.
      robot::ForwardKinematics(model, state.q, &data, state.X_WR);
      for (std::size_t f = 0; f < feet.size(); ++f)
        s.p_WSole.push_back(data.X_WL[feet[f].sole_link].translation());
      s.sole_contact = foot_touched;
      std::fill(foot_touched.begin(), foot_touched.end(), false);
      if (!report.fell || t <= report.fall_time) {
        if (s.com_margin < report.min_com_margin) {
          report.min_com_margin = s.com_margin;
          report.min_com_margin_time = t;
        }
        if (s.zmp_margin < report.min_zmp_margin) {
          report.min_zmp_margin = s.zmp_margin;
          report.min_zmp_margin_time = t;
        }
      }
      report.series.push_back(s);
      window.Clear();
      window_tracking = 0.0;
    }
    if (options.record_states && step % state_every == 0) report.states.push_back(state);
    if (options.realtime)
      std::this_thread::sleep_until(wall_start + std::chrono::duration<double>(t));
  }
  report.simulated = static_cast<double>(report.steps) * dt;
  report.wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  for (int i = 0; i < model.num_positions(); ++i) {
    if (!world->simulated(i)) continue;
    const robot::Joint& j = model.joints()[model.position_joints()[i]];
    report.peak_torques.push_back({j.name, peak[i], j.effort});
  }
  return report;
}

}  // namespace odori::playback
