#include "renders/posture_render.h"

#include "renders/image_io.h"

namespace odori::renders {

Result<Image> RenderPosture(SceneRenderer& renderer, const robot::RobotModel& model,
                            const Eigen::VectorXd& q, const PostureView& view) {
  auto scene = BuildScene(model, q, view.scene);
  if (!scene.ok()) return scene.error();
  const Eigen::AlignedBox3d framed = view.frame ? view.frame->merged(scene->bounds) : scene->bounds;
  auto render = [&](View v, const RenderSettings& settings) {
    const double aspect = static_cast<double>(settings.width) / settings.height;
    const Camera camera =
        view.camera && !view.sheet ? *view.camera : PresetCamera(v, framed, aspect);
    return renderer.Render(*scene, camera, settings);
  };
  Result<Image> image = Image{};
  if (view.sheet) {
    RenderSettings panel = view.settings;
    panel.width = view.settings.width / 3;
    std::vector<Image> panels;
    for (View v : {View::kFront, View::kSide, View::kThreeQuarter}) {
      auto one = render(v, panel);
      if (!one.ok()) return one.error();
      DrawLabel(&*one, std::string(ViewName(v)));
      panels.push_back(std::move(*one));
    }
    image = Grid(panels, static_cast<int>(panels.size()), /*gap=*/0);
  } else {
    image = render(view.view, view.settings);
    if (!image.ok()) return image.error();
  }
  DrawCaption(&*image, view.caption);
  return image;
}

}  // namespace odori::renders
