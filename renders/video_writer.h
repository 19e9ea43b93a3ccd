#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string_view>

#include "common/result.h"
#include "renders/image.h"
#include "renders/media_file.h"

namespace odori::renders {

/// Moving pictures: MP4 (H.264, AAC) for players, WebM (VP9, Opus) for browsers that prefer free
/// codecs, both with the music when there is any, or an animated WebP (no sound) for previews
/// that a browser shows inline as an image.
enum class VideoFormat { kMp4, kWebm, kAnimatedWebp };

/// "mp4" / "webm" / "webp" by name or by a file's extension.
std::optional<VideoFormat> ParseVideoFormat(std::string_view name);
std::optional<VideoFormat> VideoFormatFromPath(const std::filesystem::path& path);

/// Writes frames of one size into a temporary file and renames it into place on Finish(), so a
/// failure or an abandoned writer leaves no partial video behind.
class VideoWriter {
 public:
  /// Error if the folder cannot be written, the size is odd-shaped for the codec, fps is not
  /// in (0, 120], or there is sound for a format without any (animated WebP). The sound lasts as
  /// long as the frames added: the music is cut there, or silence follows it.
  static Result<std::unique_ptr<VideoWriter>> Open(const std::filesystem::path& path,
                                                   VideoFormat format, int width, int height,
                                                   double fps, const Soundtrack* sound = nullptr);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Appends a frame. Precondition (checked): the size given to Open().
  Result<void> Add(const Image& frame);
  /// Completes the file and moves it to its path.
  Result<void> Finish();

 private:
  struct Impl;
  explicit VideoWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace odori::renders
