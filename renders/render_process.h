#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

#include "common/result.h"
#include "renders/render_wire.h"
#include "renders/scene_renderer.h"

namespace odori::renders {

/// A renderer in a worker process of its own (the `odori-render-worker` program), drawing the
/// same pixels as `Renderer`. GL contexts in one process share Mesa's one rasterizer, so
/// renderers in threads barely draw in parallel; in processes they do, and a crash inside the
/// GL driver takes down one worker, not the server. One owner at a time (not thread-safe).
class RenderProcess final : public SceneRenderer {
 public:
  struct Options {
    /// The worker's own llvmpipe threads (Mesa's LP_NUM_THREADS): 0 draws on the worker's one
    /// thread (best with as many workers as cores); negative leaves Mesa's default. A value
    /// the user set in the environment wins.
    int rasterizer_threads = -1;
    /// The worker program; empty for `WorkerProgram()`.
    std::filesystem::path program;
    /// A worker that takes longer than this to start or to answer one picture is taken for
    /// stuck: it is killed and replaced, and the picture fails.
    std::chrono::milliseconds answer_timeout{60'000};
  };

  /// Starts the worker and waits until its GL context is made. Error if the program is missing,
  /// cannot start, or cannot make a context (with the worker's own words).
  static Result<std::unique_ptr<RenderProcess>> Start(const Options& options);
  /// Closes the worker's socket (it exits at end of input) and waits for it; one still there
  /// after `answer_timeout` is killed.
  ~RenderProcess() override;
  RenderProcess(const RenderProcess&) = delete;
  RenderProcess& operator=(const RenderProcess&) = delete;

  /// Errors from the renderer come back as they are. If the worker dies or is stuck while
  /// drawing, the error says so and a new worker is started for the next picture. A mesh's
  /// triangles are sent to the worker the first time a scene draws it; later scenes refer to
  /// it by id (within SentMeshes' budget).
  Result<Image> Render(const Scene& scene, const Camera& camera,
                       const RenderSettings& settings) override;

  /// Where the worker program is: $ODORI_RENDER_WORKER if set, else beside the running
  /// program, else where this build put it; none if none of them exists.
  static std::optional<std::filesystem::path> WorkerProgram();

  [[nodiscard]] pid_t pid() const { return pid_; }
  /// What the worker holds of the meshes sent to it.
  [[nodiscard]] const SentMeshes& sent_meshes() const { return sent_; }

 private:
  RenderProcess(Options options, pid_t pid, int fd);
  void Stop();

  Options options_;
  pid_t pid_ = -1;
  int fd_ = -1;  // our end of the socket pair
  SentMeshes sent_;
};

}  // namespace odori::renders
