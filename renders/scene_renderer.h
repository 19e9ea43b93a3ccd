#pragma once

#include "common/result.h"
#include "renders/image.h"
#include "renders/render_settings.h"
#include "renders/scene.h"

namespace odori::renders {

/// Something that turns a scene seen by a camera into pixels: a GL context in this process
/// (`Renderer`) or one in a worker process of its own (`RenderProcess`).
class SceneRenderer {
 public:
  virtual ~SceneRenderer() = default;
  /// Renders a scene from a camera. Error for a size outside 16..4096. The same inputs give the
  /// same pixels.
  virtual Result<Image> Render(const Scene& scene, const Camera& camera,
                               const RenderSettings& settings) = 0;
};

}  // namespace odori::renders
