// The only file that sees libwebp's animation encoder; MP4 and WebM go through media_file.
#include "renders/video_writer.h"

#include <unistd.h>
#include <webp/encode.h>
#include <webp/mux.h>

#include <fstream>

#include "common/check.h"
#include "common/file_io.h"

namespace odori::renders {

std::optional<VideoFormat> ParseVideoFormat(std::string_view name) {
  if (name == "mp4") return VideoFormat::kMp4;
  if (name == "webm") return VideoFormat::kWebm;
  if (name == "webp") return VideoFormat::kAnimatedWebp;
  return std::nullopt;
}

std::optional<VideoFormat> VideoFormatFromPath(const std::filesystem::path& path) {
  return ParseVideoFormat(LowercaseExtension(path));
}

struct VideoWriter::Impl {
  std::filesystem::path path, tmp;
  VideoFormat format = VideoFormat::kMp4;
  int width = 0, height = 0;
  double fps = 25;
  int frames = 0;
  bool finished = false;
  std::unique_ptr<MediaFileWriter> media;  // MP4 and WebM
  WebPAnimEncoder* webp = nullptr;

  ~Impl() {
    if (webp) WebPAnimEncoderDelete(webp);
    media.reset();  // closes the file before it is removed
    std::error_code ec;
    if (!finished) std::filesystem::remove(tmp, ec);
  }
};

VideoWriter::VideoWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
VideoWriter::~VideoWriter() = default;

Result<std::unique_ptr<VideoWriter>> VideoWriter::Open(const std::filesystem::path& path,
                                                       VideoFormat format, int width, int height,
                                                       double fps, const Soundtrack* sound) {
  if (!(fps > 0 && fps <= 120)) return Fail("fps", "must be in (0, 120]");
  if (sound && format == VideoFormat::kAnimatedWebp)
    return Fail(path.string(), "an animated WebP has no sound: write .mp4 or .webm for music");
  if (width < 16 || height < 16 || width % 2 || height % 2)
    return Fail("size", "video frames need even sizes of at least 16 pixels");
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  // The temporary name keeps the extension: the container is chosen from it.
  impl->tmp =
      path.parent_path() / (".tmp-" + std::to_string(getpid()) + "-" + path.filename().string());
  impl->format = format;
  impl->width = width;
  impl->height = height;
  impl->fps = fps;
  {
    std::ofstream probe(impl->tmp, std::ios::binary);
    if (!probe) return Fail(path.string(), "cannot write (is the folder there and writable?)");
  }
  if (format != VideoFormat::kAnimatedWebp) {
    auto media = MediaFileWriter::Open(
        impl->tmp, format == VideoFormat::kMp4 ? MediaContainer::kMp4 : MediaContainer::kWebm,
        width, height, fps, sound);
    if (!media.ok()) return Fail(path.string(), media.error().message);
    impl->media = std::move(*media);
  } else {
    WebPAnimEncoderOptions options;
    if (!WebPAnimEncoderOptionsInit(&options)) return Fail("webp", "library version mismatch");
    options.anim_params.loop_count = 0;  // loop forever
    impl->webp = WebPAnimEncoderNew(width, height, &options);
    if (!impl->webp) return Fail(path.string(), "cannot start an animated WebP");
  }
  return std::unique_ptr<VideoWriter>(new VideoWriter(std::move(impl)));
}

Result<void> VideoWriter::Add(const Image& frame) {
  Impl& v = *impl_;
  ODORI_CHECK(frame.width == v.width && frame.height == v.height && !v.finished);
  if (v.media) {
    if (auto added = v.media->Add(frame); !added.ok())
      return Fail(v.path.string(), added.error().message);
  } else {
    WebPConfig config;
    WebPPicture picture;
    if (!WebPConfigInit(&config) || !WebPPictureInit(&picture))
      return Fail("webp", "library version mismatch");
    config.quality = 75;
    config.method = 0;  // fastest
    picture.width = frame.width;
    picture.height = frame.height;
    picture.use_argb = 1;
    if (!WebPPictureImportRGB(&picture, frame.rgb.data(), frame.width * 3))
      return Fail("webp", "out of memory");
    const int timestamp_ms = static_cast<int>(1000.0 * v.frames / v.fps);
    const bool ok = WebPAnimEncoderAdd(v.webp, &picture, timestamp_ms, &config) != 0;
    WebPPictureFree(&picture);
    if (!ok)
      return Fail("webp", std::string("cannot add a frame: ") + WebPAnimEncoderGetError(v.webp));
  }
  ++v.frames;
  return {};
}

Result<void> VideoWriter::Finish() {
  Impl& v = *impl_;
  if (v.frames == 0) return Fail(v.path.string(), "no frames to write");
  if (v.media) {
    if (auto done = v.media->Finish(); !done.ok())
      return Fail(v.path.string(), done.error().message);
  } else {
    const int end_ms = static_cast<int>(1000.0 * v.frames / v.fps);
    WebPData data;
    WebPDataInit(&data);
    if (!WebPAnimEncoderAdd(v.webp, nullptr, end_ms, nullptr) ||
        !WebPAnimEncoderAssemble(v.webp, &data))
      return Fail("webp", std::string("cannot assemble: ") + WebPAnimEncoderGetError(v.webp));
    std::ofstream out(v.tmp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data.bytes), static_cast<std::streamsize>(data.size));
    WebPDataClear(&data);
    if (!out) return Fail(v.path.string(), "write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(v.tmp, v.path, ec);
  if (ec) return Fail(v.path.string(), "cannot move the video into place: " + ec.message());
  v.finished = true;
  return {};
}

}  // namespace odori::renders
