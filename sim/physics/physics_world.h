#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "common/result.h"
#include "sim/robot/robot_model.h"

namespace odori::physics {

/// How the world is stepped and the robot driven. The defaults are the cheapest settings that
/// keep NAO's joint tracking error under 0.01 rad on the bundled routines (see bench/).
struct PhysicsSettings {
  double time_step = 1e-3;    ///< s; one Step() advances exactly this much
  int solver_iterations = 5;  ///< sequential-impulse iterations per step
  double gravity = 9.81;      ///< m/s^2, along -z
  /// Coulomb friction of the ground; the robot's links have 1, Bullet multiplies the two.
  double ground_friction = 0.8;
  /// Position feedback of the joint motors: the fraction of the position error the motor tries
  /// to remove per step, on top of the target velocity (Bullet's motor kp).
  double position_gain = 0.2;
  /// Joint limits as unilateral constraints (they only act when a joint is pushed to its limit).
  bool joint_limits = true;
  /// Bolt the root to the world (for reference chains and tests; the robot stands freely).
  bool fixed_base = false;
  /// Links lighter than this without collision shapes (NAO's 2 mg grippers) are not simulated:
  /// their joints follow the targets kinematically. Featherstone dislikes near-zero inertias.
  double min_link_mass = 1e-3;
};

/// A contact between a robot link and the ground after a step.
struct GroundContact {
  int link = -1;                                         ///< RobotModel link index
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();         ///< point on the ground (m)
  double normal_force = 0.0;                             ///< N, >= 0
  Eigen::Vector3d friction_W = Eigen::Vector3d::Zero();  ///< tangential force (N)
};

/// The simulated robot at one instant, in RobotModel terms.
struct RobotState {
  double time = 0.0;
  Eigen::VectorXd q;   ///< joint positions, model layout (unsimulated joints hold their targets)
  Eigen::VectorXd qd;  ///< joint velocities
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();  ///< pose of the root link
  Eigen::Vector3d p_WCom = Eigen::Vector3d::Zero();        ///< whole-body centre of mass
};

/// One Bullet world holding one robot on a flat ground plane (z = 0). Not thread-safe: use one
/// world per thread. Bullet stays behind this interface; every Bullet object is owned here.
class PhysicsWorld {
 public:
  /// Builds a btMultiBody from the model (floating root; inertials diagonalised into principal
  /// frames; the URDF collision primitives, and collision meshes as convex hulls of at most 64 of
  /// their vertices (a link whose collision mesh is missing has no shape for it); joint limits;
  /// one motor per simulated joint whose torque is bounded by the URDF effort and whose
  /// commanded speed by the URDF velocity), with the robot at configuration q0 and root pose
  /// X_WR0, at rest.
  /// Error if the model has no movable joints, a link with a non-positive-definite inertia, or
  /// settings that cannot be simulated (non-positive step or iterations, negative friction).
  static Result<std::unique_ptr<PhysicsWorld>> Create(const robot::RobotModel& model,
                                                      const PhysicsSettings& settings,
                                                      const Eigen::VectorXd& q0,
                                                      const Eigen::Isometry3d& X_WR0);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  /// Motor targets for the next steps: positions and velocities in model layout. Mimic joints
  /// follow their masters' targets (NAO: RHipYawPitch takes LHipYawPitch's).
  void SetJointTargets(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

  /// Advances one fixed step. Returns false (and stops advancing) once the state is no longer
  /// finite, so an exploding simulation is reported, never propagated.
  bool Step();

  [[nodiscard]] double time() const;
  [[nodiscard]] bool finite() const;
  [[nodiscard]] const PhysicsSettings& settings() const;

  /// The robot's state now.
  void ReadState(RobotState* state) const;
  /// Robot-ground contacts found by the last step, with the forces the solver applied.
  [[nodiscard]] const std::vector<GroundContact>& contacts() const;
  /// |torque| each joint's motor applied in the last step (N m), model q layout; 0 for joints
  /// that are not simulated.
  [[nodiscard]] const Eigen::VectorXd& joint_torques() const;
  /// Whether joint q index i is simulated (false: massless child, follows its target).
  [[nodiscard]] bool simulated(int q_index) const;

 private:
  struct Impl;
  explicit PhysicsWorld(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace odori::physics
