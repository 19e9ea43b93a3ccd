// Picture and video options shared by the commands that draw.
#include "server/app/picture_options.h"

#include <cstdio>
#include <future>
#include <sstream>
#include <thread>

#include "common/file_io.h"
#include "renders/video_writer.h"
#include "server/app/progress.h"

namespace odori::app {

void AddPictureOptions(CLI::App* cmd, PictureArgs* a, bool out_required,
                       const std::string& out_help, const std::string& out_flag) {
  auto* out = cmd->add_option(out_flag, a->out, out_help);
  if (out_required) out->required();
  cmd->add_option("--size", a->size, "WIDTHxHEIGHT, from 256x256 to 1920x1080")
      ->capture_default_str();
  cmd->add_option("--view", a->view, "front, side, three-quarter or top")
      ->check(CLI::IsMember({"front", "side", "three-quarter", "top"}))
      ->capture_default_str();
  cmd->add_option("--camera", a->camera, "any camera: px,py,pz,tx,ty,tz[,fov_deg] in metres, z up");
  cmd->add_option("--format", a->format, "png, jpeg or webp (default: from --out)");
  cmd->add_option("--caption", a->caption, "text under the picture (default: what it shows)");
  cmd->add_flag("--no-caption", a->no_caption, "no caption");
  cmd->add_flag("--sheet", a->sheet, "front, side and three-quarter views side by side");
  cmd->add_option("--aa", a->aa, "antialiasing of the robot's edges: msaa (4x) or none")
      ->check(CLI::IsMember({"msaa", "none"}))
      ->capture_default_str();
}

Result<std::pair<int, int>> ParseImageSize(const std::string& flag, const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream size(text);
  if (!(size >> w >> x >> h) || x != 'x' || !size.eof())
    return Fail(flag + " " + text, "expected WIDTHxHEIGHT, e.g. 640x480");
  if (w < 256 || h < 256 || w > 1920 || h > 1080)
    return Fail(flag + " " + text, "must be from 256x256 to 1920x1080");
  return std::pair{w, h};
}

Result<std::vector<renders::Image>> RenderAll(renders::RenderService& service,
                                              std::vector<renders::RenderJob> jobs,
                                              const std::string& label) {
  std::vector<std::future<Result<renders::RenderedImage>>> futures;
  for (renders::RenderJob& job : jobs) futures.push_back(service.Submit(std::move(job)));
  std::vector<renders::Image> cells;
  ProgressBar bar(label);
  for (auto& f : futures) {
    ODORI_ASSIGN_OR_RETURN(image, f.get());
    cells.push_back(*image.pixels);
    bar.Update(static_cast<std::int64_t>(cells.size()), static_cast<std::int64_t>(futures.size()));
  }
  bar.Finish();
  return cells;
}

Result<renders::PostureView> ToView(const PictureArgs& a, const std::string& default_caption) {
  renders::PostureView v;
  ODORI_ASSIGN_OR_RETURN(size, ParseImageSize("--size", a.size));
  v.settings.width = size.first;
  v.settings.height = size.second;
  v.settings.antialiasing =
      a.aa == "none" ? renders::Antialiasing::kNone : renders::Antialiasing::kMsaa4;
  v.view = *renders::ParseView(a.view);
  if (!a.camera.empty()) {
    std::vector<double> n;
    std::istringstream in(a.camera);
    std::string item;
    while (std::getline(in, item, ',')) {
      try {
        n.push_back(std::stod(item));
      } catch (const std::exception&) {
        return Fail("--camera", "'" + item + "' is not a number");
      }
    }
    if (n.size() != 6 && n.size() != 7)
      return Fail("--camera", "expected px,py,pz,tx,ty,tz[,fov_deg]");
    renders::Camera c;
    c.position = {n[0], n[1], n[2]};
    c.target = {n[3], n[4], n[5]};
    if (n.size() == 7) c.fov_y_deg = n[6];
    if ((c.position - c.target).norm() < 1e-6 || !(c.fov_y_deg > 1 && c.fov_y_deg < 170))
      return Fail("--camera",
                  "needs a position away from the target and a field of view in (1, 170) degrees");
    v.camera = c;
  }
  v.sheet = a.sheet;
  v.caption = a.no_caption ? "" : (a.caption.empty() ? default_caption : a.caption);
  return v;
}

Result<renders::ImageFormat> ImageFormatOf(const PictureArgs& a) {
  auto format =
      a.format.empty() ? renders::FormatFromPath(a.out) : renders::ParseImageFormat(a.format);
  if (!format)
    return Fail(a.format.empty() ? "--out " + a.out : "--format " + a.format,
                "unknown image format (use png, jpeg or webp)");
  return *format;
}

Result<void> WriteImage(const renders::Image& image, renders::ImageFormat format,
                        const std::string& path) {
  auto bytes = renders::EncodeImage(image, format);
  if (!bytes.ok()) return bytes.error();
  return WriteFileAtomically(
      path, std::string_view(reinterpret_cast<const char*>(bytes->data()), bytes->size()));
}

Result<std::unique_ptr<renders::RenderService>> StartService(int workers) {
  const int n =
      workers > 0 ? workers : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return renders::RenderService::Start({n, 64u << 20});
}

Result<void> WriteVideo(const robot::RobotModel& model, const std::string& robot_key,
                        const std::vector<renders::VideoFrame>& frames, double fps,
                        const PictureArgs& a, const std::string& default_caption, int workers,
                        const renders::Soundtrack* sound) {
  auto format = renders::VideoFormatFromPath(a.out);
  if (!format) return Fail("--out " + a.out, "renders to .mp4, .webm or .webp (animated)");
  if (!(fps > 0 && fps <= 120)) return Fail("--fps", "must be in (0, 120]");
  ODORI_ASSIGN_OR_RETURN(view, ToView(a, default_caption));
  renders::RoutineVideo video;
  video.view = view.view;
  video.settings = view.settings;
  video.fps = fps;
  video.caption = view.caption;
  ODORI_ASSIGN_OR_RETURN(writer, renders::VideoWriter::Open(a.out, *format, video.settings.width,
                                                            video.settings.height, fps, sound));
  ODORI_ASSIGN_OR_RETURN(service, StartService(workers));
  ProgressBar bar("rendering frames");
  auto written = renders::RenderVideo(*service, robot_key, model, frames, video, writer.get(),
                                      [&](int done, int total) { bar.Update(done, total); });
  bar.Finish();
  if (!written.ok()) return written.error();
  std::printf("wrote %s: %d frames at %g fps (%dx%d)%s\n", a.out.c_str(), *written, fps,
              video.settings.width, video.settings.height,
              sound ? ", with the music from its first beat" : "");
  return {};
}

}  // namespace odori::app
