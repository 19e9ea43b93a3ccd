#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/result.h"
#include "renders/image.h"
#include "renders/image_io.h"
#include "renders/media_file.h"
#include "renders/posture_render.h"
#include "renders/render_service.h"
#include "renders/routine_render.h"
#include "sim/robot/robot_model.h"

namespace odori::app {

/// Picture options the render and play commands share.
struct PictureArgs {
  std::string out;
  std::string size = "640x480";
  std::string view = "front";
  std::string camera;  // "px,py,pz,tx,ty,tz[,fov]"
  std::string format;
  std::string caption;
  bool no_caption = false;
  bool sheet = false;
  std::string aa = "msaa";
};

/// `out_flag` (--out by default; required when `out_required`), --size, --view, --camera,
/// --format, --caption, --no-caption, --sheet, --aa. `out_help` says what the file is.
void AddPictureOptions(CLI::App* cmd, PictureArgs* a, bool out_required = true,
                       const std::string& out_help = "image file (.png, .jpg, .webp)",
                       const std::string& out_flag = "--out,-o");

/// WIDTHxHEIGHT within the renderer's 256x256 to 1920x1080; the Error names `flag`.
Result<std::pair<int, int>> ParseImageSize(const std::string& flag, const std::string& text);

/// Renders raw jobs in parallel on the service with a progress bar labelled `label`; the
/// pictures in job order, or the first Error.
Result<std::vector<renders::Image>> RenderAll(renders::RenderService& service,
                                              std::vector<renders::RenderJob> jobs,
                                              const std::string& label);

/// The view the options ask for, with `default_caption` unless --caption/--no-caption.
Result<renders::PostureView> ToView(const PictureArgs& a, const std::string& default_caption);

/// The image format --format names, or --out's extension.
Result<renders::ImageFormat> ImageFormatOf(const PictureArgs& a);

/// Encodes and writes the picture; the file appears whole or not at all.
Result<void> WriteImage(const renders::Image& image, renders::ImageFormat format,
                        const std::string& path);

/// A render service with `workers` threads (0: one per core).
Result<std::unique_ptr<renders::RenderService>> StartService(int workers);

/// Renders frames at `fps` into a.out (.mp4, .webm or animated .webp) with a progress bar, with
/// `sound` when given; prints what it wrote. Nothing is left at a.out on an Error.
Result<void> WriteVideo(const robot::RobotModel& model, const std::string& robot_key,
                        const std::vector<renders::VideoFrame>& frames, double fps,
                        const PictureArgs& a, const std::string& default_caption, int workers,
                        const renders::Soundtrack* sound = nullptr);

}  // namespace odori::app
