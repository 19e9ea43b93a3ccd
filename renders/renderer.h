#pragma once

#include <memory>

#include "common/result.h"
#include "renders/image.h"
#include "renders/render_settings.h"
#include "renders/scene.h"
#include "renders/scene_renderer.h"

namespace odori::renders {

/// Draws scenes off-screen: Blinn-Phong shading under a key and a fill light, a floor with a
/// 10 cm grid fading into a neutral background, the key light's shadow projected on the floor,
/// antialiased edges. Owns its GL context, so it belongs to the thread that created it.
///
/// Every context in a process shares Mesa's one llvmpipe rasterizer (behind a lock), so two
/// renderers in two threads draw little faster than one: for parallel drawing, give each its
/// own process (`RenderProcess`).
class Renderer final : public SceneRenderer {
 public:
  /// Creates the context and GL resources on the calling thread.
  static Result<std::unique_ptr<Renderer>> Create();
  ~Renderer() override;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  Result<Image> Render(const Scene& scene, const Camera& camera,
                       const RenderSettings& settings) override;

 private:
  struct Gl;
  explicit Renderer(std::unique_ptr<Gl> gl);
  std::unique_ptr<Gl> gl_;
};

}  // namespace odori::renders
