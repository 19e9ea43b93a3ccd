#include "sim/physics/physics_world.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletCollisionCommon.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

namespace odori::physics {
namespace {

using robot::JointType;
using robot::RobotModel;
using robot::Shape;

// Collision groups: the robot touches only the ground. Self-collision is not simulated: the
// primitives overlap at the joints, and postures are checked kinematically before playback.
constexpr int kGroundGroup = 1 << 6;
constexpr int kRobotGroup = 1 << 7;

btVector3 ToBt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d FromBt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

btQuaternion ToBt(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return {q.x(), q.y(), q.z(), q.w()};
}

btTransform ToBt(const Eigen::Isometry3d& x) {
  return btTransform(ToBt(Eigen::Matrix3d(x.linear())), ToBt(Eigen::Vector3d(x.translation())));
}

Eigen::Isometry3d FromBt(const btTransform& x) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btQuaternion q = x.getRotation();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
  out.translation() = FromBt(x.getOrigin());
  return out;
}

// A link's mass properties in the form Featherstone wants: the principal frame I of the
// inertia (origin at the COM, axes along the eigenvectors) in the link frame L, and the
// diagonal inertia in that frame.
struct PrincipalInertia {
  double mass = 0.0;
  Eigen::Isometry3d X_LI = Eigen::Isometry3d::Identity();
  Eigen::Vector3d diagonal = Eigen::Vector3d::Zero();
};

Result<PrincipalInertia> Principal(const robot::Link& link, double min_mass) {
  PrincipalInertia out;
  out.mass = std::max(link.inertial.mass, min_mass);
  out.X_LI.translation() = link.inertial.p_LCom;
  if (link.inertial.mass < min_mass) {
    // A massless frame that carries collision shapes: a small solid sphere keeps Featherstone
    // well conditioned without changing the dynamics measurably.
    const double r = 0.01;
    out.diagonal.setConstant(0.4 * out.mass * r * r);
    return out;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(link.inertial.I_Com);
  if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() <= 0.0)
    return Error{"link " + link.name, "the inertia matrix is not positive definite"};
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  out.X_LI.linear() = axes;
  out.diagonal = eig.eigenvalues();
  return out;
}

// A collision mesh as a convex hull of at most kHullPoints of its vertices (scaled): the
// farthest vertex along each of kHullPoints directions spread evenly over the sphere (a
// Fibonacci lattice). A box keeps its eight corners exactly: every octant holds directions.
constexpr int kHullPoints = 64;

std::unique_ptr<btConvexHullShape> HullOf(const robot::TriangleMesh& mesh,
                                          const Eigen::Vector3d& scale) {
  std::vector<Eigen::Vector3d> points(mesh.vertex_count());
  for (std::size_t i = 0; i < points.size(); ++i)
    points[i] = mesh.position(i).cast<double>().cwiseProduct(scale);
  std::vector<std::size_t> chosen;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < kHullPoints; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / kHullPoints;
    const double r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d direction(r * std::cos(golden * k), r * std::sin(golden * k), z);
    std::size_t best = 0;
    for (std::size_t i = 1; i < points.size(); ++i)
      if (points[i].dot(direction) > points[best].dot(direction)) best = i;
    chosen.push_back(best);
  }
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  auto hull = std::make_unique<btConvexHullShape>();
  for (std::size_t i : chosen) hull->addPoint(ToBt(points[i]), /*recalculateLocalAabb=*/false);
  hull->recalcLocalAabb();
  return hull;
}

// Whether link i or any link below it has mass worth simulating or collision shapes.
bool SubtreeMatters(const RobotModel& model, int link, double min_mass) {
  const robot::Link& l = model.links()[link];
  if (l.inertial.mass >= min_mass || !l.collisions.empty()) return true;
  for (int j : l.child_joints)
    if (SubtreeMatters(model, model.joints()[j].child_link, min_mass)) return true;
  return false;
}

}  // namespace

struct PhysicsWorld::Impl {
  const RobotModel& model;
  PhysicsSettings settings;

  // Bullet objects, declared in construction order; destroyed in reverse by ~Impl.
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::unique_ptr<btBoxShape> ground_shape;
  std::unique_ptr<btRigidBody> ground;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;

  // Mapping between the model and the multibody.
  std::vector<int> bullet_link_of_model_link;  // -1 base, -2 not simulated
  std::vector<int> model_link_of_bullet_link;  // index b + 1 (b = -1 is the base)
  std::vector<int> bullet_link_of_q;           // -2 when the joint is not simulated
  std::vector<btMultiBodyJointMotor*> motor_of_q;
  // A limit's two solver rows cost as much as a motor's even while the joint is far from it,
  // and they push only on a joint that would cross the limit within the step. So a limit is in
  // the world only while its joint is within reach of it (see ReachOfLimits).
  struct Limit {
    btMultiBodyJointLimitConstraint* constraint = nullptr;
    int link = 0;  // Bullet link
    double lower = 0.0, upper = 0.0;
    bool in_world = false;
  };
  std::vector<Limit> limits;
  std::vector<Eigen::Isometry3d> X_LI_of_model_link;
  std::vector<double> mass_of_bullet_link;  // index b + 1

  Eigen::VectorXd target_q;
  Eigen::VectorXd target_qd;
  Eigen::VectorXd torques;
  std::vector<GroundContact> contacts;
  double time = 0.0;
  bool finite = true;

  Impl(const RobotModel& m, const PhysicsSettings& s) : model(m), settings(s) {}
  ~Impl() {
    if (world) {
      for (auto& c : constraints) world->removeMultiBodyConstraint(c.get());  // absent: no-op
      if (body) world->removeMultiBody(body.get());
      for (auto& c : colliders) world->removeCollisionObject(c.get());
      if (ground) world->removeRigidBody(ground.get());
    }
  }

  void GatherContacts();
  bool StateIsFinite() const;
  void ReachOfLimits();
};

PhysicsWorld::PhysicsWorld(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PhysicsWorld::~PhysicsWorld() = default;

Result<std::unique_ptr<PhysicsWorld>> PhysicsWorld::Create(const RobotModel& model,
                                                           const PhysicsSettings& settings,
                                                           const Eigen::VectorXd& q0,
                                                           const Eigen::Isometry3d& X_WR0) {
  if (!(settings.time_step > 0.0) || settings.time_step > 0.05)
    return Error{"physics.time_step", "must be in (0, 0.05] s"};
  if (settings.solver_iterations < 1 || settings.solver_iterations > 1000)
    return Error{"physics.solver_iterations", "must be in 1..1000"};
  if (!(settings.ground_friction >= 0.0)) return Error{"physics.ground_friction", "must be >= 0"};
  if (!(settings.position_gain > 0.0) || settings.position_gain > 1.0)
    return Error{"physics.position_gain", "must be in (0, 1]"};
  if (model.num_positions() == 0) return Error{"robot " + model.name(), "has no movable joints"};
  bool any_shape = false;
  for (const robot::Link& l : model.links()) any_shape = any_shape || !l.collisions.empty();
  // Bullet solves constraints per simulation island, and a body without colliders has none.
  if (!any_shape) return Error{"robot " + model.name(), "has no collision shapes to simulate"};
  if (q0.size() != model.num_positions())
    return Error{"initial configuration", "has " + std::to_string(q0.size()) +
                                              " values, the robot " +
                                              std::to_string(model.num_positions()) + " joints"};

  auto impl = std::make_unique<Impl>(model, settings);
  Impl& w = *impl;
  const int num_links = static_cast<int>(model.links().size());

  // Which model links become multibody links: the root is the base; a link is dropped when
  // nothing in its subtree has mass or shape (sensor frames, soles, NAO's grippers).
  w.bullet_link_of_model_link.assign(num_links, -2);
  w.bullet_link_of_model_link[0] = -1;
  w.model_link_of_bullet_link.push_back(0);
  w.X_LI_of_model_link.assign(num_links, Eigen::Isometry3d::Identity());
  std::vector<PrincipalInertia> inertia(num_links);
  for (int l = 0; l < num_links; ++l) {
    if (l > 0 &&
        (!SubtreeMatters(model, l, settings.min_link_mass) ||
         w.bullet_link_of_model_link[model.joints()[model.links()[l].parent_joint].parent_link] ==
             -2))
      continue;
    auto p = Principal(model.links()[l], settings.min_link_mass);
    if (!p.ok()) return p.error();
    inertia[l] = *p;
    w.X_LI_of_model_link[l] = p->X_LI;
    if (l > 0) {
      w.bullet_link_of_model_link[l] = static_cast<int>(w.model_link_of_bullet_link.size()) - 1;
      w.model_link_of_bullet_link.push_back(l);
    }
  }
  const int bullet_links = static_cast<int>(w.model_link_of_bullet_link.size()) - 1;

  w.collision_config = std::make_unique<btDefaultCollisionConfiguration>();
  w.dispatcher = std::make_unique<btCollisionDispatcher>(w.collision_config.get());
  w.broadphase = std::make_unique<btDbvtBroadphase>();
  w.solver = std::make_unique<btMultiBodyConstraintSolver>();
  w.world = std::make_unique<btMultiBodyDynamicsWorld>(w.dispatcher.get(), w.broadphase.get(),
                                                       w.solver.get(), w.collision_config.get());
  w.world->setGravity(btVector3(0, 0, -settings.gravity));
  w.world->getSolverInfo().m_numIterations = settings.solver_iterations;

  // The ground: a thick static box whose top face is z = 0 (box-box contacts give a full
  // manifold under a flat foot at once, unlike a plane).
  w.ground_shape = std::make_unique<btBoxShape>(btVector3(50, 50, 0.5));
  btRigidBody::btRigidBodyConstructionInfo ground_info(0.0, nullptr, w.ground_shape.get());
  ground_info.m_startWorldTransform.setIdentity();
  ground_info.m_startWorldTransform.setOrigin(btVector3(0, 0, -0.5));
  ground_info.m_friction = settings.ground_friction;
  w.ground = std::make_unique<btRigidBody>(ground_info);
  w.world->addRigidBody(w.ground.get(), kGroundGroup, kRobotGroup);

  const PrincipalInertia& base = inertia[0];
  w.body = std::make_unique<btMultiBody>(bullet_links, base.mass, ToBt(base.diagonal),
                                         settings.fixed_base, /*canSleep=*/false);
  w.mass_of_bullet_link.push_back(base.mass);
  for (int b = 0; b < bullet_links; ++b) {
    const int l = w.model_link_of_bullet_link[b + 1];
    const robot::Joint& joint = model.joints()[model.links()[l].parent_joint];
    const int parent_b = w.bullet_link_of_model_link[joint.parent_link];
    const Eigen::Isometry3d& X_PI = w.X_LI_of_model_link[joint.parent_link];
    const Eigen::Isometry3d& X_CI = w.X_LI_of_model_link[l];
    // Joint frame J (= child link frame at q = 0) seen from the parent's and child's principal
    // frames; Bullet wants the rotation that maps parent-frame vectors into this frame.
    const Eigen::Isometry3d X_PiJ = X_PI.inverse() * joint.X_PJ;
    const Eigen::Isometry3d X_CiJ = X_CI.inverse();
    const Eigen::Matrix3d R_CiPi = X_CiJ.linear() * X_PiJ.linear().transpose();
    const btVector3 pivot_in_parent = ToBt(Eigen::Vector3d(X_PiJ.translation()));
    const btVector3 pivot_to_com = ToBt(Eigen::Vector3d(-X_CiJ.translation()));
    const PrincipalInertia& in = inertia[l];
    w.mass_of_bullet_link.push_back(in.mass);
    switch (joint.type) {
      case JointType::kRevolute:
      case JointType::kContinuous:
        w.body->setupRevolute(b, in.mass, ToBt(in.diagonal), parent_b, ToBt(R_CiPi),
                              ToBt(Eigen::Vector3d(X_CiJ.linear() * joint.axis)), pivot_in_parent,
                              pivot_to_com, /*disableParentCollision=*/true);
        break;
      case JointType::kPrismatic:
        w.body->setupPrismatic(b, in.mass, ToBt(in.diagonal), parent_b, ToBt(R_CiPi),
                               ToBt(Eigen::Vector3d(X_CiJ.linear() * joint.axis)), pivot_in_parent,
                               pivot_to_com, true);
        break;
      case JointType::kFixed:
        w.body->setupFixed(b, in.mass, ToBt(in.diagonal), parent_b, ToBt(R_CiPi), pivot_in_parent,
                           pivot_to_com);
        break;
    }
  }
  w.body->finalizeMultiDof();
  w.body->setLinearDamping(0.0);
  w.body->setAngularDamping(0.0);
  w.body->setHasSelfCollision(false);
  w.body->setBaseWorldTransform(ToBt(X_WR0 * w.X_LI_of_model_link[0]));

  // Joint positions and the q <-> multibody map; mimic joints start at their master's value.
  Eigen::VectorXd q_start = q0;
  model.ApplyMimic(&q_start);
  w.bullet_link_of_q.assign(model.num_positions(), -2);
  w.motor_of_q.assign(model.num_positions(), nullptr);
  for (int i = 0; i < model.num_positions(); ++i) {
    const int j = model.position_joints()[i];
    const int b = w.bullet_link_of_model_link[model.joints()[j].child_link];
    if (b < 0) continue;
    w.bullet_link_of_q[i] = b;
    w.body->setJointPos(b, q_start[i]);
    w.body->setJointVel(b, 0.0);
  }
  w.world->addMultiBody(w.body.get());

  // Colliders: the URDF collision primitives in each link's principal frame.
  for (int b = -1; b < bullet_links; ++b) {
    const int l = w.model_link_of_bullet_link[b + 1];
    const robot::Link& link = model.links()[l];
    if (link.collisions.empty()) continue;
    auto compound = std::make_unique<btCompoundShape>();
    for (const Shape& s : link.collisions) {
      std::unique_ptr<btCollisionShape> shape;
      switch (s.kind) {
        case Shape::Kind::kBox:
          shape = std::make_unique<btBoxShape>(ToBt(Eigen::Vector3d(s.size / 2.0)));
          break;
        case Shape::Kind::kCylinder:
          shape =
              std::make_unique<btCylinderShapeZ>(btVector3(s.size.x(), s.size.x(), s.size.y() / 2));
          break;
        case Shape::Kind::kSphere:
          shape = std::make_unique<btSphereShape>(s.size.x());
          break;
        case Shape::Kind::kMesh:
          if (!s.mesh || s.mesh->vertex_count() == 0) continue;
          shape = HullOf(*s.mesh, s.size);
          break;
      }
      shape->setMargin(0.001);
      compound->addChildShape(ToBt(w.X_LI_of_model_link[l].inverse() * s.X_LS), shape.get());
      w.shapes.push_back(std::move(shape));
    }
    auto collider = std::make_unique<btMultiBodyLinkCollider>(w.body.get(), b);
    collider->setCollisionShape(compound.get());
    collider->setFriction(1.0);
    w.shapes.push_back(std::move(compound));
    w.world->addCollisionObject(collider.get(), kRobotGroup, kGroundGroup);
    if (b < 0) {
      w.body->setBaseCollider(collider.get());
    } else {
      w.body->getLink(b).m_collider = collider.get();
    }
    w.colliders.push_back(std::move(collider));
  }
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  w.body->forwardKinematics(world_to_local, local_origin);
  w.body->updateCollisionObjectWorldTransforms(world_to_local, local_origin);

  // Motors (torque <= effort, commanded speed <= velocity) and limits.
  for (int i = 0; i < model.num_positions(); ++i) {
    const int b = w.bullet_link_of_q[i];
    if (b < 0) continue;
    const robot::Joint& joint = model.joints()[model.position_joints()[i]];
    auto motor = std::make_unique<btMultiBodyJointMotor>(w.body.get(), b, 0.0,
                                                         joint.effort * settings.time_step);
    if (joint.velocity > 0) motor->setRhsClamp(joint.velocity);
    motor->finalizeMultiDof();  // allocates what getAppliedImpulse reads before the first solve
    w.motor_of_q[i] = motor.get();
    w.world->addMultiBodyConstraint(motor.get());
    w.constraints.push_back(std::move(motor));
    if (settings.joint_limits && joint.type != JointType::kContinuous &&
        joint.lower < joint.upper) {
      auto limit = std::make_unique<btMultiBodyJointLimitConstraint>(w.body.get(), b, joint.lower,
                                                                     joint.upper);
      w.limits.push_back({limit.get(), b, joint.lower, joint.upper, false});
      w.constraints.push_back(std::move(limit));
    }
  }

  w.torques = Eigen::VectorXd::Zero(model.num_positions());
  auto out = std::unique_ptr<PhysicsWorld>(new PhysicsWorld(std::move(impl)));
  out->SetJointTargets(q0, Eigen::VectorXd::Zero(model.num_positions()));
  return out;
}

void PhysicsWorld::SetJointTargets(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  Impl& w = *impl_;
  ODORI_CHECK(q.size() == w.model.num_positions() && qd.size() == q.size());
  w.target_q = q;
  w.target_qd = qd;
  w.model.ApplyMimic(&w.target_q);
  w.model.ApplyMimic(&w.target_qd);
  for (int i = 0; i < w.model.num_positions(); ++i) {
    btMultiBodyJointMotor* motor = w.motor_of_q[i];
    if (!motor) continue;
    motor->setPositionTarget(w.target_q[i], w.settings.position_gain);
    motor->setVelocityTarget(w.target_qd[i], 1.0);
  }
}

bool PhysicsWorld::Step() {
  Impl& w = *impl_;
  if (!w.finite) return false;
  w.ReachOfLimits();
  w.world->stepSimulation(w.settings.time_step, 0, w.settings.time_step);
  w.time += w.settings.time_step;
  w.finite = w.StateIsFinite();
  if (!w.finite) {
    w.contacts.clear();
    return false;
  }
  for (int i = 0; i < w.model.num_positions(); ++i) {
    btMultiBodyJointMotor* motor = w.motor_of_q[i];
    w.torques[i] = motor ? std::abs(motor->getAppliedImpulse(0)) / w.settings.time_step : 0.0;
  }
  w.GatherContacts();
  return true;
}

void PhysicsWorld::Impl::ReachOfLimits() {
  // Within reach: closer than four steps at the joint's speed, and never closer than 0.02 rad
  // (at 1 kHz, a joint 20 rad/s faster after the step than before it). Farther, the limit's rows
  // would apply no impulse, so leaving them out changes nothing but the solver's work.
  constexpr double kAlwaysWithin = 0.02;  // rad
  const double dt = settings.time_step;
  for (Limit& l : limits) {
    const double q = body->getJointPos(l.link);
    const double reach = kAlwaysWithin + 4.0 * std::abs(body->getJointVel(l.link)) * dt;
    const bool near = q - l.lower < reach || l.upper - q < reach;
    if (near == l.in_world) continue;
    if (near)
      world->addMultiBodyConstraint(l.constraint);
    else
      world->removeMultiBodyConstraint(l.constraint);
    l.in_world = near;
  }
}

bool PhysicsWorld::Impl::StateIsFinite() const {
  const btVector3& p = body->getBasePos();
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) return false;
  for (int b = 0; b < body->getNumLinks(); ++b)
    if (!std::isfinite(body->getJointPos(b)) || !std::isfinite(body->getJointVel(b))) return false;
  return true;
}

void PhysicsWorld::Impl::GatherContacts() {
  contacts.clear();
  const double dt = settings.time_step;
  const int manifolds = dispatcher->getNumManifolds();
  for (int m = 0; m < manifolds; ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    const bool ground_is_b = manifold->getBody1() == ground.get();
    const btCollisionObject* other = ground_is_b ? manifold->getBody0() : manifold->getBody1();
    if (!ground_is_b && manifold->getBody0() != ground.get()) continue;
    const auto* collider = btMultiBodyLinkCollider::upcast(other);
    if (!collider) continue;
    const int model_link = model_link_of_bullet_link[collider->m_link + 1];
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      const btManifoldPoint& pt = manifold->getContactPoint(c);
      if (pt.getDistance() > 0.002 && pt.m_appliedImpulse <= 0.0) continue;
      GroundContact out;
      out.link = model_link;
      out.p_W = FromBt(ground_is_b ? pt.getPositionWorldOnB() : pt.getPositionWorldOnA());
      out.normal_force = std::max(0.0, static_cast<double>(pt.m_appliedImpulse)) / dt;
      out.friction_W = FromBt(pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                              pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2) /
                       dt;
      if (!ground_is_b) out.friction_W = -out.friction_W;
      contacts.push_back(out);
    }
  }
}

double PhysicsWorld::time() const { return impl_->time; }
bool PhysicsWorld::finite() const { return impl_->finite; }
const PhysicsSettings& PhysicsWorld::settings() const { return impl_->settings; }
const std::vector<GroundContact>& PhysicsWorld::contacts() const { return impl_->contacts; }
const Eigen::VectorXd& PhysicsWorld::joint_torques() const { return impl_->torques; }
bool PhysicsWorld::simulated(int q_index) const { return impl_->bullet_link_of_q.at(q_index) >= 0; }

void PhysicsWorld::ReadState(RobotState* state) const {
  const Impl& w = *impl_;
  state->time = w.time;
  state->q = w.target_q;
  state->qd = w.target_qd;
  for (int i = 0; i < w.model.num_positions(); ++i) {
    const int b = w.bullet_link_of_q[i];
    if (b < 0) continue;
    state->q[i] = w.body->getJointPos(b);
    state->qd[i] = w.body->getJointVel(b);
  }
  state->X_WR = FromBt(w.body->getBaseWorldTransform()) * w.X_LI_of_model_link[0].inverse();
  // Multibody link frames sit at the links' centres of mass.
  Eigen::Vector3d weighted = w.mass_of_bullet_link[0] * FromBt(w.body->getBasePos());
  double mass = w.mass_of_bullet_link[0];
  for (int b = 0; b < w.body->getNumLinks(); ++b) {
    weighted +=
        w.mass_of_bullet_link[b + 1] * FromBt(w.body->localPosToWorld(b, btVector3(0, 0, 0)));
    mass += w.mass_of_bullet_link[b + 1];
  }
  state->p_WCom = weighted / mass;
}

}  // namespace odori::physics
