// Imagination (Algorithm 1 and the two-joint variant) with the k-d index and with the naive
// quadratic scan, on the bundled paper case.
#include <benchmark/benchmark.h>

#include "bench/bench_support.h"
#include "server/space/imagination.h"

namespace odori::bench {
namespace {

using space::ImagineOptions;
using space::IndexKind;

void Run(benchmark::State& state, ImagineOptions options, const char* target) {
  const BundledCase& b = Bundled();
  std::int64_t kept = 0, candidates = 0;
  for (auto _ : state) {
    state.PauseTiming();
    space::DanceSpace s = b.learned;
    state.ResumeTiming();
    const auto report = space::Imagine(&s, &b.robot.couplings, options);
    kept = report.kept();
    candidates = 0;
    for (const auto& l : report.limbs) candidates += l.candidates;
    benchmark::DoNotOptimize(s);
  }
  state.counters["candidates"] = static_cast<double>(candidates);
  state.counters["kept"] = static_cast<double>(kept);
  state.counters["peak_rss_MiB"] = PeakRssMiB();
  state.SetLabel(target);
}

// The paper-scale space: L1 + L2, one joint at a time.
void BM_SingleJoint_L1L2_Index(benchmark::State& state) {
  Run(state, ImagineOptions{}, "target < 20 ms");
}
void BM_SingleJoint_L1L2_Naive(benchmark::State& state) {
  ImagineOptions o;
  o.index = IndexKind::kNaive;
  Run(state, o, "baseline for the index");
}
BENCHMARK(BM_SingleJoint_L1L2_Index)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SingleJoint_L1L2_Naive)->Unit(benchmark::kMillisecond);

// The two-joint L2 space from the 7 learned elements, in full with the index.
void BM_TwoJoint_L2_Index(benchmark::State& state) {
  ImagineOptions o;
  o.joints_per_change = 2;
  o.limbs = {1};
  Run(state, o, "target < 10 s and < 2048 MiB peak");
}
BENCHMARK(BM_TwoJoint_L2_Index)->Unit(benchmark::kMillisecond)->Iterations(1);

// The same work capped at N candidates, index against naive scan: the naive cost grows with
// the square of the space, the index's barely.
void BM_TwoJoint_L2_Capped(benchmark::State& state, IndexKind kind) {
  ImagineOptions o;
  o.joints_per_change = 2;
  o.limbs = {1};
  o.index = kind;
  o.max_candidates = state.range(0);
  Run(state, o, kind == IndexKind::kNaive ? "naive scan" : "k-d index");
}
BENCHMARK_CAPTURE(BM_TwoJoint_L2_Capped, Index, IndexKind::kKdForest)
    ->Arg(20'000)
    ->Arg(80'000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TwoJoint_L2_Capped, Naive, IndexKind::kNaive)
    ->Arg(20'000)
    ->Arg(80'000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace odori::bench

BENCHMARK_MAIN();
