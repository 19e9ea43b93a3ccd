#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string_view>

#include "common/result.h"
#include "renders/image.h"

namespace odori::renders {

/// Moving pictures: MP4 (MPEG-4 part 2 through OpenCV's FFmpeg backend) for players, or an
/// animated WebP for previews that a browser shows inline.
enum class VideoFormat { kMp4, kAnimatedWebp };

/// "mp4" / "webp" by name or by a file's extension.
std::optional<VideoFormat> ParseVideoFormat(std::string_view name);
std::optional<VideoFormat> VideoFormatFromPath(const std::filesystem::path& path);

/// Writes frames of one size into a temporary file and renames it into place on Finish(), so a
/// failure or an abandoned writer leaves no partial video behind.
class VideoWriter {
 public:
  /// Error if the folder cannot be written, the size is odd-shaped for the codec, or fps is not
  /// in (0, 120].
  static Result<std::unique_ptr<VideoWriter>> Open(const std::filesystem::path& path,
                                                   VideoFormat format, int width, int height,
                                                   double fps);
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
