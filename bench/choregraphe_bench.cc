// A Choregraphe dance in: a 150 s timeline at 25 fps with a key every 2-4 frames on each of
// NAO's 26 joints (about 32,000 keys, a pose at almost every frame), read (XML, Choregraphe's
// curves at every pose, clamping) and then learned into the bundled space.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>

#include "bench/bench_support.h"
#include "server/space/choregraphe_behavior.h"

namespace odori::bench {
namespace {

constexpr int kFps = 25;
constexpr int kSeconds = 150;

// The dance: each joint swings through (and a little past) its range, keys spaced 2-4 frames
// by a fixed seed; hands in unit 1, every other joint in degrees.
const std::string& Dance() {
  static const std::string xar = [] {
    const space::SpaceDefinition& def = Bundled().definition;
    std::mt19937 rng(2024);
    std::string curves;
    for (std::size_t j = 0; j < def.joints.size(); ++j) {
      const space::JointDomain& k = def.joints[j];
      const bool hand = k.unit == space::Unit::kPercent;
      curves += "<ActuatorCurve name=\"value\" actuator=\"" + k.name + "\" mute=\"0\" unit=\"" +
                (hand ? "1" : "0") + "\">\n";
      const double mid = (k.lower + k.upper) / 2, half = 0.55 * (k.upper - k.lower);
      for (int frame = 1 + static_cast<int>(j % 3); frame <= kFps * kSeconds;
           frame += 2 + static_cast<int>(rng() % 3)) {
        const double v = mid + half * std::sin(frame * (0.02 + 0.003 * static_cast<double>(j)));
        char key[96];
        std::snprintf(key, sizeof key, "<Key frame=\"%d\" value=\"%g\" />\n", frame,
                      hand ? v / 100.0 : v);
        curves += key;
      }
      curves += "</ActuatorCurve>\n";
    }
    return "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<ChoregrapheProject "
           "xmlns=\"http://www.ald.softbankrobotics.com/schema/choregraphe/project.xsd\" "
           "xar_version=\"3\">\n<Box name=\"root\" id=\"-1\"><Input name=\"onStart\" "
           "nature=\"2\" id=\"2\" /><Timeline enable=\"0\"><BehaviorLayer name=\"l\">"
           "<BehaviorKeyframe name=\"k\" index=\"1\"><Diagram>\n<Box name=\"Dance\" id=\"1\">"
           "<Input name=\"onStart\" nature=\"2\" id=\"2\" /><Timeline enable=\"1\" fps=\"25\" "
           "start_frame=\"1\" end_frame=\"-1\"><ActuatorList model=\"\">\n" +
           curves +
           "</ActuatorList></Timeline></Box>\n<Link inputowner=\"1\" indexofinput=\"2\" "
           "outputowner=\"0\" indexofoutput=\"2\" />\n</Diagram></BehaviorKeyframe>"
           "</BehaviorLayer></Timeline></Box>\n</ChoregrapheProject>\n";
  }();
  return xar;
}

Result<std::vector<space::Demonstration>> ReadDance() {
  return space::ReadChoregrapheBehavior(Dance(), "dance/behavior_1/behavior.xar", "dance",
                                        Bundled().robot.model, Bundled().definition);
}

void BM_ReadChoregrapheDance(benchmark::State& state) {
  std::size_t poses = 0;
  for (auto _ : state) {
    auto read = ReadDance();
    if (!read.ok()) state.SkipWithError(read.error().ToString().c_str());
    poses = read->front().poses.size();
    benchmark::DoNotOptimize(read);
  }
  state.counters["poses"] = static_cast<double>(poses);
  state.counters["xml_MB"] = static_cast<double>(Dance().size()) / 1e6;
  state.SetLabel("read: XML, curves at every pose, clamping; part of the < 100 ms import");
}
BENCHMARK(BM_ReadChoregrapheDance)->Unit(benchmark::kMillisecond);

// What `odori space learn` does before it writes: read, then learn into the bundled space.
void BM_ImportChoregrapheDance(benchmark::State& state) {
  space::DanceSpace s = Bundled().learned;
  const space::SpaceMark mark = s.Mark();
  std::int64_t elements = 0;
  for (auto _ : state) {
    auto read = ReadDance();
    if (!read.ok()) state.SkipWithError(read.error().ToString().c_str());
    auto learned = space::Learn(&s, Bundled().robot.model, read->front());
    if (!learned.ok()) state.SkipWithError(learned.error().ToString().c_str());
    elements = 0;
    for (std::int64_t n : learned->new_elements) elements += n;
    state.PauseTiming();
    s.TruncateTo(mark);
    state.ResumeTiming();
  }
  state.counters["new_elements"] = static_cast<double>(elements);
  state.SetLabel("target < 100 ms for a 150 s dance, 25 fps, 26 joints (read + learn)");
}
BENCHMARK(BM_ImportChoregrapheDance)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace odori::bench

BENCHMARK_MAIN();
