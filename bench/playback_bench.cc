// Physics playback: the real-time factor (simulated seconds per wall second, one core) of NAO
// dancing at 1 kHz for solver iteration counts, with the joint tracking error each gives, next
// to a bare 26-joint chain with the same settings built through the same code; and the time to
// turn a 60 s routine into a balanced trajectory (trajectories, static and ZMP compensation).
#include <benchmark/benchmark.h>

#include <random>

#include "bench/bench_robot.h"
#include "sim/balance/support.h"
#include "sim/playback/playback.h"
#include "sim/playback/routine_plan.h"

namespace odori::bench {
namespace {

const std::vector<balance::Foot>& Feet() {
  static const std::vector<balance::Foot> feet = *balance::FindFeet(Nao());
  return feet;
}

// A dance: a new upper-body posture every `interval` seconds (head and arms anywhere within
// 80% of their ranges), knees bending and straightening, both feet down.
std::vector<motion::Keypose> Dance(double seconds, double interval, std::uint64_t seed) {
  const robot::RobotModel& nao = Nao();
  std::mt19937_64 rng(seed);
  std::vector<motion::Keypose> out;
  for (int k = 0; k * interval <= seconds + 1e-9; ++k) {
    Eigen::VectorXd q = nao.ZeroConfiguration();
    for (int i = 0; i < nao.num_positions(); ++i) {
      const robot::Joint& j = nao.joints()[nao.position_joints()[i]];
      const bool upper = j.name.find("Head") == 0 || j.name.find("Shoulder") != std::string::npos ||
                         j.name.find("Elbow") != std::string::npos ||
                         j.name.find("Wrist") != std::string::npos ||
                         j.name.find("Hand") != std::string::npos;
      const double mid = 0.5 * (j.lower + j.upper), half = 0.4 * (j.upper - j.lower);
      q[i] = upper ? mid + std::uniform_real_distribution<double>(-half, half)(rng)
                   : std::clamp(0.0, j.lower, j.upper);
    }
    const double bend = (k % 2) ? 0.35 : 0.0;  // a small squat every other keypose
    for (const char* side : {"L", "R"}) {
      q[*nao.FindPosition(std::string(side) + "HipPitch")] = -bend;
      q[*nao.FindPosition(std::string(side) + "KneePitch")] = 2 * bend;
      q[*nao.FindPosition(std::string(side) + "AnklePitch")] = -bend;
    }
    nao.ApplyMimic(&q);
    out.push_back({k * interval, q});
  }
  return out;
}

const motion::JointTrajectory& DanceTrajectory() {
  static const motion::JointTrajectory t = [] {
    balance::LegIk ik(Nao(), Feet());
    auto plan = playback::PlanRoutine(ik, Dance(10.0, 0.5, 1));
    if (!plan.ok()) std::abort();
    return plan->trajectory;
  }();
  return t;
}

void BM_NaoPlayback(benchmark::State& state) {
  playback::PlaybackOptions options;
  options.physics.solver_iterations = static_cast<int>(state.range(0));
  options.physics.time_step = 1.0 / static_cast<double>(state.range(1));
  options.tail = 0.0;
  playback::PlaybackReport report;
  for (auto _ : state) {
    auto r = playback::Play(Nao(), Feet(), DanceTrajectory(), options);
    if (!r.ok()) {
      state.SkipWithError(r.error().ToString().c_str());
      return;
    }
    report = std::move(*r);
  }
  state.counters["realtime_x"] = benchmark::Counter(
      report.simulated * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["track_err_rad"] = report.max_tracking_error;
  state.counters["fell"] = report.fell ? 1 : 0;
  state.SetLabel(report.max_tracking_joint +
                 " tracks worst; target at 1 kHz >= 10x real time, >= 80% of the bare chain, "
                 "error < 0.01 rad");
}
BENCHMARK(BM_NaoPlayback)
    ->ArgNames({"iterations", "hz"})
    ->Args({5, 1000})
    ->Args({10, 1000})
    ->Args({20, 1000})
    ->Args({50, 1000})
    ->Args({5, 500})
    ->Args({10, 500})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// 26 revolute joints in a row, alternating axes, bolted to the world 2 m up and pointing up,
// so that its small spheres never reach the ground: the multibody and its motors alone.
const robot::RobotModel& BareChain() {
  static const robot::RobotModel model = [] {
    std::vector<robot::Link> links(27);
    std::vector<robot::Joint> joints(26);
    for (int l = 0; l < 27; ++l) {
      links[l].name = "link" + std::to_string(l);
      links[l].inertial.mass = 0.2;
      links[l].inertial.p_LCom = Eigen::Vector3d(0, 0, 0.025);
      links[l].inertial.I_Com = Eigen::Vector3d(1e-4, 1e-4, 5e-5).asDiagonal();
      if (l > 0) links[l].parent_joint = l - 1;
      if (l < 26) links[l].child_joints = {l};
      robot::Shape sphere;
      sphere.kind = robot::Shape::Kind::kSphere;
      sphere.size = Eigen::Vector3d(0.01, 0, 0);
      links[l].collisions.push_back(sphere);
    }
    for (int j = 0; j < 26; ++j) {
      robot::Joint& joint = joints[j];
      joint.name = "joint" + std::string(j < 10 ? "0" : "") + std::to_string(j);
      joint.type = robot::JointType::kRevolute;
      joint.parent_link = j;
      joint.child_link = j + 1;
      joint.X_PJ.translation() = Eigen::Vector3d(0, 0, 0.05);
      joint.axis = j % 2 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      joint.lower = -1.0;
      joint.upper = 1.0;
      joint.velocity = 6.4;
      joint.effort = 3.0;
    }
    return robot::RobotModel("bare_chain", std::move(links), std::move(joints));
  }();
  return model;
}

void BM_BareChain1kHz(benchmark::State& state) {
  const robot::RobotModel& chain = BareChain();
  physics::PhysicsSettings settings;
  settings.solver_iterations = static_cast<int>(state.range(0));
  settings.fixed_base = true;
  const int n = chain.num_positions();
  Eigen::VectorXd q(n), qd(n);
  double simulated = 0;
  for (auto _ : state) {
    const Eigen::Isometry3d X_WBase(Eigen::Translation3d(0, 0, 2.0));
    auto world = physics::PhysicsWorld::Create(chain, settings, Eigen::VectorXd::Zero(n), X_WBase);
    if (!world.ok()) {
      state.SkipWithError(world.error().ToString().c_str());
      return;
    }
    physics::RobotState s;
    for (int step = 0; step < 10000; ++step) {
      const double t = step * 1e-3;
      for (int i = 0; i < n; ++i) {
        q[i] = 0.5 * std::sin(2.0 * t + 0.3 * i);
        qd[i] = 1.0 * std::cos(2.0 * t + 0.3 * i);
      }
      (*world)->SetJointTargets(q, qd);
      (*world)->Step();
      (*world)->ReadState(&s);
    }
    simulated += 10.0;
  }
  state.counters["realtime_x"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.SetLabel("bare 26-joint chain, motors, no contacts: the reference");
}
BENCHMARK(BM_BareChain1kHz)
    ->ArgName("iterations")
    ->Arg(5)
    ->Arg(10)
    ->Arg(20)
    ->Arg(50)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_PlanRoutine60s(benchmark::State& state) {
  balance::LegIk ik(Nao(), Feet());
  const auto keyposes = Dance(60.0, 0.5, 2);
  playback::RoutinePlan plan;
  for (auto _ : state) {
    auto p = playback::PlanRoutine(ik, keyposes);
    if (!p.ok()) {
      state.SkipWithError(p.error().ToString().c_str());
      return;
    }
    plan = std::move(*p);
  }
  state.counters["zmp_iters"] = plan.zmp.iterations;
  state.counters["zmp_margin_mm"] = 1000 * plan.planned_min_zmp_margin;
  state.SetLabel("121 keyposes: trajectory + static + ZMP compensation; target < 100 ms");
}
BENCHMARK(BM_PlanRoutine60s)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace odori::bench

BENCHMARK_MAIN();
