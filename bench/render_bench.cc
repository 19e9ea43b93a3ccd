// Off-screen rendering throughput: postures per second through the render service (1 and 2
// workers, each in a worker process of its own, and for comparison 2 workers in this process),
// the same NAO with every shape a mesh, the three-view sheet, the time to the first image, and a
// bare loop drawing the same primitives without shading, floor, shadow or antialiasing (in this
// process's threads, and in worker processes), all at 640x480 PNG.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <numbers>
#include <thread>

#include "bench/bench_robot.h"
#include "renders/image_io.h"
#include "renders/mesh.h"
#include "renders/render_process.h"
#include "renders/render_service.h"
#include "renders/renderer.h"
#include "renders/routine_render.h"
#include "renders/video_writer.h"

namespace odori::bench {
namespace {

// A different posture for every n, so that nothing comes from the cache.
Eigen::VectorXd Posture(int n) {
  const robot::RobotModel& nao = Nao();
  Eigen::VectorXd q(nao.num_positions());
  for (int i = 0; i < nao.num_positions(); ++i) {
    const robot::Joint& j = nao.joints()[nao.position_joints()[i]];
    const double t = 0.5 + 0.4 * std::sin(0.37 * n + 1.3 * i);
    q[i] = j.lower + t * (j.upper - j.lower);
  }
  nao.ApplyMimic(&q);
  return q;
}

// NAO with each of its shapes a mesh of its own: the same triangles as the unit primitives the
// renderer draws, with the shape's size baked in, so each link's mesh is distinct (as a robot's
// mesh files are) and the picture is NAO's.
const robot::RobotModel& MeshNao() {
  static const robot::RobotModel model = [] {
    std::vector<robot::Link> links = Nao().links();
    for (robot::Link& link : links)
      for (robot::Shape& s : link.drawn) {
        renders::Mesh unit;
        Eigen::Vector3f scale;
        switch (s.kind) {
          case robot::Shape::Kind::kCylinder:
            unit = renders::UnitCylinder();
            scale = Eigen::Vector3d(s.size.x(), s.size.x(), s.size.y()).cast<float>();
            break;
          case robot::Shape::Kind::kSphere:
            unit = renders::UnitSphere();
            scale = Eigen::Vector3f::Constant(static_cast<float>(s.size.x()));
            break;
          default:
            unit = renders::UnitBox();
            scale = s.size.cast<float>();
        }
        auto mesh = std::make_shared<robot::TriangleMesh>();
        mesh->vertices = unit.vertices;
        for (std::size_t v = 0; v < mesh->vertex_count(); ++v) {
          Eigen::Vector3f::Map(&mesh->vertices[6 * v]) =
              Eigen::Vector3f::Map(&mesh->vertices[6 * v]).cwiseProduct(scale);
          Eigen::Vector3f::Map(&mesh->vertices[6 * v + 3]) =
              Eigen::Vector3f::Map(&mesh->vertices[6 * v + 3]).cwiseQuotient(scale).normalized();
        }
        mesh->indices.assign(unit.indices.begin(), unit.indices.end());
        mesh->parts = {{0, static_cast<std::uint32_t>(mesh->indices.size()), std::nullopt}};
        robot::FinishMesh(mesh.get());
        s.kind = robot::Shape::Kind::kMesh;
        s.size = Eigen::Vector3d::Ones();
        s.mesh = std::move(mesh);
      }
    return robot::RobotModel(Nao().name(), std::move(links), Nao().joints());
  }();
  return model;
}

renders::RenderJob Job(int n, bool sheet, renders::Antialiasing aa, bool meshes = false) {
  renders::RenderJob job;
  job.robot_key = meshes ? "nao-meshes" : "nao";
  job.model = meshes ? &MeshNao() : &Nao();
  job.q = Posture(n);
  job.view.settings.width = sheet ? 1920 : 640;
  job.view.settings.height = 480;
  job.view.sheet = sheet;
  job.view.settings.antialiasing = aa;
  job.view.view = renders::View::kThreeQuarter;
  return job;
}

int next_posture = 0;

void ServiceThroughput(benchmark::State& state, bool sheet, const char* target,
                       renders::Antialiasing aa = renders::Antialiasing::kMsaa4,
                       bool worker_processes = true, bool meshes = false) {
  renders::RenderService::Options options;
  options.workers = static_cast<int>(state.range(0));
  options.cache_bytes = 64u << 20;
  options.worker_processes = worker_processes;
  auto service = renders::RenderService::Start(options);
  if (!service.ok()) {
    state.SkipWithError(service.error().ToString().c_str());
    return;
  }
  constexpr int kBatch = 40;
  for (auto _ : state) {
    std::vector<std::future<Result<renders::RenderedImage>>> futures;
    for (int i = 0; i < kBatch; ++i)
      futures.push_back((*service)->Submit(Job(next_posture++, sheet, aa, meshes)));
    for (auto& f : futures)
      if (!f.get().ok()) state.SkipWithError("render failed");
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
  state.SetLabel(target);
}

void BM_Posture640x480Png(benchmark::State& state) {
  ServiceThroughput(state, false, "target >= 200/s with 2 workers, >= 60% of the bare loop");
}
BENCHMARK(BM_Posture640x480Png)
    ->ArgName("workers")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The same robot with every shape a mesh (sent to each worker once, then named by id).
void BM_MeshNao640x480Png(benchmark::State& state) {
  ServiceThroughput(state, false,
                    "NAO's shapes as meshes: target within 10% of BM_Posture640x480Png",
                    renders::Antialiasing::kMsaa4, /*worker_processes=*/true, /*meshes=*/true);
}
BENCHMARK(BM_MeshNao640x480Png)
    ->ArgName("workers")
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The same with both workers' contexts in this process: they share Mesa's one rasterizer.
void BM_Posture640x480PngWorkersInProcess(benchmark::State& state) {
  ServiceThroughput(state, false, "both contexts in this process (for comparison)",
                    renders::Antialiasing::kMsaa4, /*worker_processes=*/false);
}
BENCHMARK(BM_Posture640x480PngWorkersInProcess)
    ->ArgName("workers")
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The same without antialiasing, to show what smoothing the robot's edges costs.
void BM_Posture640x480PngNoAntialiasing(benchmark::State& state) {
  ServiceThroughput(state, false, "no antialiasing (for comparison)", renders::Antialiasing::kNone);
}
BENCHMARK(BM_Posture640x480PngNoAntialiasing)
    ->ArgName("workers")
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_Sheet3x640x480Png(benchmark::State& state) {
  ServiceThroughput(state, true, "three views a picture");
}
BENCHMARK(BM_Sheet3x640x480Png)
    ->ArgName("workers")
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The baseline: per thread its own renderer (made by `make`, inside the timing), flat colours,
// no floor/shadow/antialiasing, PNG.
void BareLoop(benchmark::State& state,
              const std::function<Result<std::unique_ptr<renders::SceneRenderer>>()>& make,
              const char* label) {
  const int threads = static_cast<int>(state.range(0));
  constexpr int kPerThread = 120;  // amortises the context each thread makes
  std::vector<renders::Scene> scenes;
  for (int n = 0; n < kPerThread; ++n) scenes.push_back(*renders::BuildScene(Nao(), Posture(n)));
  renders::RenderSettings bare;
  bare.antialiasing = renders::Antialiasing::kNone;
  bare.floor = false;
  bare.shadow = false;
  bare.shading = false;
  for (auto _ : state) {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&] {
        auto r = make();
        if (!r.ok()) return;
        for (const renders::Scene& s : scenes) {
          auto image = (*r)->Render(
              s, renders::PresetCamera(renders::View::kThreeQuarter, s.bounds, 4.0 / 3.0), bare);
          benchmark::DoNotOptimize(renders::EncodeImage(*image, renders::ImageFormat::kPng));
        }
      });
    for (std::thread& t : pool) t.join();
  }
  state.SetItemsProcessed(state.iterations() * threads * kPerThread);
  state.SetLabel(label);
}

void BM_BareLoop640x480Png(benchmark::State& state) {
  BareLoop(
      state,
      []() -> Result<std::unique_ptr<renders::SceneRenderer>> {
        ODORI_ASSIGN_OR_RETURN(r, renders::Renderer::Create());
        return std::unique_ptr<renders::SceneRenderer>(std::move(r));
      },
      "bare: same primitives, no shading/floor/shadow/AA (includes context creation)");
}
BENCHMARK(BM_BareLoop640x480Png)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The bare loop again, each thread drawing through a worker process of its own (as the
// service's workers do), so that the two contexts do not share a rasterizer.
void BM_BareLoop640x480PngWorkerProcesses(benchmark::State& state) {
  BareLoop(
      state,
      []() -> Result<std::unique_ptr<renders::SceneRenderer>> {
        renders::RenderProcess::Options options;
        options.rasterizer_threads = 0;
        ODORI_ASSIGN_OR_RETURN(r, renders::RenderProcess::Start(options));
        return std::unique_ptr<renders::SceneRenderer>(std::move(r));
      },
      "bare, one worker process per thread (includes starting them)");
}
BENCHMARK(BM_BareLoop640x480PngWorkerProcesses)
    ->ArgName("processes")
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// A routine to video: frames drawn by the service (2 workers), encoded in order. 640x480 MP4 at
// 25 fps; and what a routine session hands its evaluators: 7 s at 12 fps, 360x360, as animated
// WebP (no music) or MP4.
void BM_RoutineVideo(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0)), height = static_cast<int>(state.range(1));
  const auto format = static_cast<renders::VideoFormat>(state.range(2));
  const double fps = static_cast<double>(state.range(3));
  const double seconds = static_cast<double>(state.range(4));
  auto service = renders::RenderService::Start({2, 16u << 20});
  if (!service.ok()) {
    state.SkipWithError(service.error().ToString().c_str());
    return;
  }
  // Blending through five postures.
  const int last = static_cast<int>(std::lround(seconds * fps));
  std::vector<renders::VideoFrame> frames_in;
  for (int f = 0; f <= last; ++f) {
    const double x = 4.0 * f / last;
    const int k = std::min(static_cast<int>(x), 3);
    const double u = x - k;
    frames_in.push_back({(1 - u) * Posture(1000 + k) + u * Posture(1001 + k), {}});
  }
  renders::RoutineVideo video;
  video.fps = fps;
  video.settings.width = width;
  video.settings.height = height;
  const bool mp4 = format == renders::VideoFormat::kMp4;
  const auto path = std::filesystem::temp_directory_path() /
                    ("odori-bench-" + std::to_string(getpid()) + (mp4 ? ".mp4" : ".webp"));
  int frames = 0;
  for (auto _ : state) {
    auto writer = renders::VideoWriter::Open(path, format, width, height, video.fps);
    auto n = renders::RenderVideo(**service, "nao", Nao(), frames_in, video, writer->get());
    if (!n.ok()) state.SkipWithError(n.error().ToString().c_str());
    frames += n.ok() ? *n : 0;
  }
  std::filesystem::remove(path);
  state.SetItemsProcessed(frames);
  state.SetLabel(std::string("video frames per second (items/s), 2 workers, ") +
                 (mp4 ? "MP4" : "animated WebP"));
}
BENCHMARK(BM_RoutineVideo)
    ->ArgNames({"w", "h", "format", "fps", "s"})
    ->Args({640, 480, static_cast<int>(renders::VideoFormat::kMp4), 25, 2})
    ->Args({360, 360, static_cast<int>(renders::VideoFormat::kAnimatedWebp), 12, 7})
    ->Args({360, 360, static_cast<int>(renders::VideoFormat::kMp4), 12, 7})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Context creation, shader compilation and the first 640x480 picture, on a fresh thread.
void BM_FirstImage(benchmark::State& state) {
  for (auto _ : state) {
    std::thread t([] {
      auto r = renders::Renderer::Create();
      auto s = renders::BuildScene(Nao(), Posture(1));
      auto image =
          (*r)->Render(*s, renders::PresetCamera(renders::View::kFront, s->bounds, 4.0 / 3.0), {});
      benchmark::DoNotOptimize(renders::EncodeImage(*image, renders::ImageFormat::kPng));
    });
    t.join();
  }
  state.SetLabel("target < 500 ms");
}
BENCHMARK(BM_FirstImage)->Iterations(5)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace odori::bench

BENCHMARK_MAIN();
