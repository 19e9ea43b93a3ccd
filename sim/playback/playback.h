#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/result.h"
#include "sim/balance/support.h"
#include "sim/motion/joint_trajectory.h"
#include "sim/physics/physics_world.h"
#include "sim/robot/robot_model.h"

namespace odori::playback {

/// When the robot counts as fallen.
struct FallThresholds {
  double max_tilt = 0.7;             ///< rad between the torso's z axis and the vertical
  double min_height_fraction = 0.6;  ///< of the torso's starting height
};

struct PlaybackOptions {
  physics::PhysicsSettings physics;
  double tail = 1.0;        ///< s simulated after the trajectory ends: does it stay up?
  double after_fall = 0.5;  ///< s simulated after a fall (so a video shows it), then stop
  FallThresholds fall;
  /// s between balance samples (the series, the smallest margins, foot skating): fine enough to
  /// catch a short dip whatever the video's frame rate.
  double record_period = 0.01;
  bool record_states = false;   ///< keep the robot's state every state_period (for video)
  double state_period = 0.04;   ///< s between recorded states: a video's frame period
  bool realtime = false;        ///< pace the simulation to the wall clock
  /// N for a foot contact point to count in the support polygon (0: every touching point).
  double min_support_force = 0.0;
};

/// Balance at one recorded instant (averaged over the record period).
struct BalanceSample {
  double time = 0.0;
  Eigen::Vector2d com = Eigen::Vector2d::Zero();  ///< COM ground projection (m)
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();  ///< centre of pressure of the foot contacts
  double com_margin = 0.0;  ///< to the support polygon's edge, positive inside (m)
  double zmp_margin = 0.0;
  double tracking_error = 0.0;           ///< largest |q - target| over simulated joints (rad)
  std::vector<Eigen::Vector3d> p_WSole;  ///< per foot (Play's feet order): sole frame origin (m)
  std::vector<bool> sole_contact;        ///< per foot: touched the ground in the record period
};

struct JointPeak {
  std::string joint;
  double torque = 0.0;  ///< N m
  double effort = 0.0;  ///< the URDF bound
};

struct PlaybackReport {
  bool fell = false;
  double fall_time = 0.0;
  std::string fall_reason;             ///< "tilt", "height" or "contact"
  std::string touching;                ///< the first non-foot link that touched the ground
  std::vector<std::string> feet_lost;  ///< feet in support at the start, off at the fall
  bool exploded = false;               ///< the state stopped being finite
  double explode_time = 0.0;
  double min_com_margin = 0.0, min_com_margin_time = 0.0;
  double min_zmp_margin = 0.0, min_zmp_margin_time = 0.0;
  double max_tracking_error = 0.0, max_tracking_time = 0.0;
  std::string max_tracking_joint;
  std::vector<JointPeak> peak_torques;  ///< per simulated joint, model order
  double simulated = 0.0;               ///< s
  double wall = 0.0;                    ///< s
  long steps = 0;
  std::vector<BalanceSample> series;
  std::vector<physics::RobotState> states;  ///< when record_states
};

/// Plays the trajectory on the robot in Bullet, headless: the robot starts at rest in the first
/// sample's stance on flat ground, joint motors track the trajectory (positions and velocities,
/// linear between samples), and balance is watched at every step: COM and its projection, the
/// support polygon of the foot contacts, the ZMP from the contact forces, their margins, and
/// falls. Stops early after a fall or an explosion, which are reported, never thrown.
/// Error only for inputs that cannot be simulated (sizes, settings; see PhysicsWorld::Create).
Result<PlaybackReport> Play(const robot::RobotModel& model, const std::vector<balance::Foot>& feet,
                            const motion::JointTrajectory& trajectory,
                            const PlaybackOptions& options = {});

}  // namespace odori::playback
