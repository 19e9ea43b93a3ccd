// Learning from observation, what it costs: beat tracking of one minute of music (22.05 kHz
// mono), the motion's own beats and keypose detection on one minute of 120 fps capture. Target
// for the whole pipeline: one minute of 120 fps capture in under 1 s, with its music
// (BM_ObserveOneMinute120fps) and without (BM_ObserveOneMinute120fpsWithoutMusic).
#include <benchmark/benchmark.h>

#include <sstream>
#include <string_view>

#include "bench/bench_robot.h"
#include "server/observe/beat_tracker.h"
#include "server/observe/keyposes.h"
#include "server/observe/motion_beats.h"
#include "server/observe/observation.h"
#include "server/observe/retarget.h"
#include "sim/robot/coupling_limits.h"
#include "tests/server/observe/synthetic_audio.h"
#include "tests/server/observe/synthetic_dancer.h"

namespace odori::bench {
namespace {

void BM_TrackBeatsOneMinute(benchmark::State& state) {
  const auto rhythm = observe::testing::Band(112, 60.0);
  double f = 0;
  for (auto _ : state) {
    auto beats = observe::TrackBeats(rhythm.audio);
    if (!beats.ok()) {
      state.SkipWithError(beats.error().ToString().c_str());
      return;
    }
    f = observe::BeatFMeasure(beats->times, rhythm.beats);
  }
  state.counters["f_measure"] = f;
  state.SetLabel("60 s synthetic band at 112 BPM; part of the < 1 s per minute target");
}
BENCHMARK(BM_TrackBeatsOneMinute)->Unit(benchmark::kMillisecond);

// A 21-joint skeleton waving every limb for a minute at 120 fps.
std::string Capture() {
  std::ostringstream bvh;
  bvh << "HIERARCHY\nROOT Hips\n{\n OFFSET 0 90 0\n CHANNELS 6 Xposition Yposition Zposition "
         "Zrotation Xrotation Yrotation\n";
  const char* limbs[4][4] = {{"LeftArm", "LeftForeArm", "LeftHand", "L"},
                             {"RightArm", "RightForeArm", "RightHand", "R"},
                             {"LeftUpLeg", "LeftLeg", "LeftFoot", "L"},
                             {"RightUpLeg", "RightLeg", "RightFoot", "R"}};
  bvh << " JOINT Neck\n {\n  OFFSET 0 50 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"
      << "  JOINT Head\n  {\n   OFFSET 0 10 0\n   CHANNELS 3 Zrotation Xrotation Yrotation\n"
      << "   End Site\n   {\n    OFFSET 0 10 0\n   }\n  }\n }\n";
  for (auto& limb : limbs) {
    // Left limbs on +x, right on -x; the arms at the shoulders, the legs at the hips.
    const bool left = limb[3][0] == 'L', arm = std::string_view(limb[0]).ends_with("Arm");
    bvh << " JOINT " << limb[0] << "\n {\n  OFFSET " << (left ? 10 : -10) << ' ' << (arm ? 45 : 0)
        << " 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"
        << "  JOINT " << limb[1]
        << "\n  {\n   OFFSET 0 -25 0\n   CHANNELS 3 Zrotation Xrotation Yrotation\n"
        << "   JOINT " << limb[2]
        << "\n   {\n    OFFSET 0 -25 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
        << "    End Site\n    {\n     OFFSET 0 -5 0\n    }\n   }\n  }\n }\n";
  }
  bvh << "}\nMOTION\nFrames: 7200\nFrame Time: 0.0083333\n";
  for (int f = 0; f < 7200; ++f) {
    const double t = f / 120.0;
    bvh << "0 0 0 0 0 0 0 0 0 0 0 0";
    for (int c = 0; c < 36; ++c) bvh << ' ' << 30 * std::sin(2.0 * t + 0.3 * c);
    bvh << '\n';
  }
  return bvh.str();
}

void BM_KeyposesOneMinute120fps(benchmark::State& state) {
  const std::string text = Capture();
  std::vector<double> beats;
  for (double t = 0.5; t < 60; t += 0.5) beats.push_back(t);
  for (auto _ : state) {
    auto motion = observe::ParseBvh(text, "capture.bvh");
    if (!motion.ok()) {
      state.SkipWithError(motion.error().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(observe::DetectKeyposes(*motion, beats));
  }
  state.SetLabel("parse + keyposes, 7200 frames x 24 joints; part of the < 1 s per minute target");
}
BENCHMARK(BM_KeyposesOneMinute120fps)->Unit(benchmark::kMillisecond);

void BM_RetargetOneMinute120fps(benchmark::State& state) {
  auto motion = observe::ParseBvh(Capture(), "capture.bvh");
  if (!motion.ok()) {
    state.SkipWithError(motion.error().ToString().c_str());
    return;
  }
  auto map = observe::MapSkeleton(*motion);
  if (!map.ok()) {
    state.SkipWithError(map.error().ToString().c_str());
    return;
  }
  for (auto _ : state) {
    observe::RetargetReport report;
    benchmark::DoNotOptimize(observe::Retarget(*motion, *map, Nao(), {}, &report));
  }
  state.SetLabel(
      "arms and legs to NAO from bone directions, 7200 frames; part of the < 1 s target");
}
BENCHMARK(BM_RetargetOneMinute120fps)->Unit(benchmark::kMillisecond);

// A minute of the synthetic dancer: pausing on every fourth beat of 120 BPM (the band's), a
// squat and a step.
observe::testing::DancerScript MinuteOfDancing(const std::vector<double>& beats) {
  observe::testing::DancerScript script;
  for (std::size_t b = 3; b + 2 < beats.size(); b += 4) script.pauses.push_back(beats[b]);
  script.seconds = 60.0;
  script.fps = 120.0;
  script.squat_after = 2;
  script.step_after = 5;
  return script;
}

void BM_MotionBeatsOneMinute120fps(benchmark::State& state) {
  const auto music = observe::testing::DriftingBand(120, 120, 60.0);
  const auto script = MinuteOfDancing(music.beats);
  auto motion = observe::ParseBvh(observe::testing::DancerBvh(script), "dancer.bvh");
  if (!motion.ok()) {
    state.SkipWithError(motion.error().ToString().c_str());
    return;
  }
  auto detection = observe::DetectKeyposes(*motion, {});
  if (!detection.ok()) {
    state.SkipWithError(detection.error().ToString().c_str());
    return;
  }
  double bpm = 0;
  for (auto _ : state) {
    auto beats = observe::TrackMotionBeats(detection->speeds, motion->frame_time);
    if (!beats.ok()) {
      state.SkipWithError(beats.error().ToString().c_str());
      return;
    }
    bpm = beats->bpm;
  }
  state.counters["bpm"] = bpm;
  state.SetLabel(
      "the motion's own beats (pause curve, comb filter, beat train), 7200 frames; "
      "part of the < 1 s per minute target");
}
BENCHMARK(BM_MotionBeatsOneMinute120fps)->Unit(benchmark::kMillisecond);

// The whole observation of a minute of the synthetic dancer, with its music or without.
void ObserveOneMinute(benchmark::State& state, bool with_music) {
  const auto music = observe::testing::DriftingBand(120, 120, 60.0);
  const auto script = MinuteOfDancing(music.beats);
  const std::string text = observe::testing::DancerBvh(script);
  auto couplings = robot::CouplingLimits::LoadFile(std::string(ODORI_BENCH_DATA_DIR) +
                                                   "/robots/nao/coupling_limits.json");
  if (!couplings.ok()) {
    state.SkipWithError(couplings.error().ToString().c_str());
    return;
  }
  std::size_t keyposes = 0;
  double bpm = 0;
  for (auto _ : state) {
    auto motion = observe::ParseBvh(text, "dancer.bvh");
    if (!motion.ok()) {
      state.SkipWithError(motion.error().ToString().c_str());
      return;
    }
    auto o = with_music ? observe::Observe(*motion, music.audio, Nao(), *couplings)
                        : observe::Observe(*motion, Nao(), *couplings);
    if (!o.ok()) {
      state.SkipWithError(o.error().ToString().c_str());
      return;
    }
    keyposes = o->keyposes.size();
    bpm = o->beats.bpm;
  }
  state.counters["keyposes"] = static_cast<double>(keyposes);
  state.counters["pauses"] = static_cast<double>(script.pauses.size());
  state.counters["bpm"] = bpm;
  state.SetLabel(std::string("the whole observation: parse, ") +
                 (with_music ? "the music's beats" : "the motion's own beats (no music)") +
                 ", keyposes, leg tasks, retargeting and leg IK of one minute of 120 fps "
                 "capture; target < 1000 ms");
}

void BM_ObserveOneMinute120fps(benchmark::State& state) { ObserveOneMinute(state, true); }
BENCHMARK(BM_ObserveOneMinute120fps)->Unit(benchmark::kMillisecond);

void BM_ObserveOneMinute120fpsWithoutMusic(benchmark::State& state) {
  ObserveOneMinute(state, false);
}
BENCHMARK(BM_ObserveOneMinute120fpsWithoutMusic)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace odori::bench

BENCHMARK_MAIN();
