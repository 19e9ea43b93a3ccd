#pragma once

#include <memory>

#include "common/result.h"
#include "renders/image.h"
#include "renders/scene.h"

namespace odori::renders {

/// How the robot's edges are smoothed: 4x multisampling inside the robot's screen rectangle
/// only, or not at all. The floor's grid is antialiased by its shader either way.
enum class Antialiasing { kNone, kMsaa4 };

/// Picture settings. Sizes from 16 to 4096 pixels a side (the CLI allows 256x256 to 1920x1080).
struct RenderSettings {
  int width = 640;
  int height = 480;
  Antialiasing antialiasing = Antialiasing::kMsaa4;
  bool shadow = true;   ///< contact shadow of the key light on the floor
  bool floor = true;    ///< the floor with its grid
  bool shading = true;  ///< lighting; off draws flat colours (the benchmarks' bare baseline)
};

/// Draws scenes off-screen: Blinn-Phong shading under a key and a fill light, a floor with a
/// 10 cm grid fading into a neutral background, the key light's shadow projected on the floor,
/// antialiased edges. Owns its GL context, so it belongs to the thread that created it.
class Renderer {
 public:
  /// Creates the context and GL resources on the calling thread.
  static Result<std::unique_ptr<Renderer>> Create();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders a scene from a camera. Error for a size outside 16..4096. The same inputs give the
  /// same pixels.
  Result<Image> Render(const Scene& scene, const Camera& camera, const RenderSettings& settings);

 private:
  struct Gl;
  explicit Renderer(std::unique_ptr<Gl> gl);
  std::unique_ptr<Gl> gl_;
};

}  // namespace odori::renders
