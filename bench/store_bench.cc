// The SQLite store: bulk insertion of a million elements and posture lookups by id.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <random>

#include "bench/bench_support.h"
#include "server/space/sqlite_store.h"

namespace odori::bench {
namespace {

constexpr std::int64_t kElements = 1'000'000;

std::filesystem::path TempDb(const char* name) {
  auto p = std::filesystem::temp_directory_path() /
           (std::string("odori-bench-") + std::to_string(getpid()) + "-" + name + ".sqlite");
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(p.string() + suffix);
  return p;
}

void RemoveDb(const std::filesystem::path& p) {
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(p.string() + suffix);
}

// The bundled space plus a million imagined-like L2 elements (one parent, one changed joint).
space::DanceSpace MillionElementSpace() {
  space::DanceSpace s = Bundled().learned;
  space::ElementTable& t = s.mutable_elements(1);
  const space::ElementId parent = t.id(0);
  std::vector<double> v(t.values(0).begin(), t.values(0).end());
  t.Reserve(t.size() + kElements);
  for (std::int64_t i = 0; i < kElements; ++i) {
    v[i % 12] = static_cast<double>(i % 97) - 48.0;
    const space::JointChange c{static_cast<std::int32_t>(i % 12), 1.0};
    t.AppendImagined(s.NextId(), v, parent, std::span(&c, 1));
  }
  return s;
}

void BM_InsertMillionElements(benchmark::State& state) {
  const space::DanceSpace s = MillionElementSpace();
  for (auto _ : state) {
    state.PauseTiming();
    const auto path = TempDb("insert");
    auto store = space::OpenSqliteStore(path);
    if (!store.ok()) state.SkipWithError(store.error().ToString().c_str());
    state.ResumeTiming();
    auto saved = (*store)->CreateSpace(s);
    if (!saved.ok()) state.SkipWithError(saved.error().ToString().c_str());
    state.PauseTiming();
    store->reset();
    RemoveDb(path);
    state.ResumeTiming();
  }
  state.counters["elements"] = static_cast<double>(kElements);
  state.SetLabel("target < 5 s, one transaction, WAL, synchronous=FULL");
}
BENCHMARK(BM_InsertMillionElements)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_FindPostureById(benchmark::State& state) {
  // A stored space with a million elements and 100k postures composed from them.
  space::DanceSpace s = MillionElementSpace();
  std::mt19937_64 rng(7);
  const space::ElementTable& l2 = s.elements(1);
  std::vector<space::PostureId> ids;
  for (int p = 0; p < 100'000; ++p) {
    const auto row = static_cast<std::size_t>(rng() % l2.size());
    space::Posture posture{s.NextId(),
                           "composed",
                           {s.elements(0).id(p % 5), l2.id(row), s.elements(2).id(p % 5)},
                           std::nullopt,
                           0};
    ids.push_back(posture.id);
    s.AddPosture(std::move(posture));
  }
  const auto path = TempDb("lookup");
  auto store = space::OpenSqliteStore(path);
  if (!store.ok() || !(*store)->CreateSpace(s).ok()) {
    state.SkipWithError("could not build the database");
    return;
  }
  // Look up through a fresh connection, as a server that opens an existing database does.
  store->reset();
  store = space::OpenSqliteStore(path);
  if (!store.ok()) {
    state.SkipWithError(store.error().ToString().c_str());
    return;
  }
  std::size_t i = 0;
  for (auto _ : state) {
    auto found = (*store)->FindPosture(s.name(), ids[(i++ * 7919) % ids.size()]);
    benchmark::DoNotOptimize(found);
  }
  store->reset();
  RemoveDb(path);
  state.SetLabel("target < 10 us per lookup (posture + its 3 elements' values)");
}
BENCHMARK(BM_FindPostureById)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace odori::bench

BENCHMARK_MAIN();
