#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "common/result.h"
#include "renders/image.h"

namespace odori::renders {

/// Sound for a video: mono samples in [-1, 1] at `rate` per second, and the time in them that
/// plays at the video's first frame (a routine timed on a song's beats starts on one of them,
/// not at the song's start).
struct Soundtrack {
  int rate = 0;
  std::vector<float> samples;
  double start = 0.0;  ///< s into `samples`; negative plays silence first
};

/// The two containers browsers play with sound: MP4 with H.264 and AAC, WebM with VP9 and Opus.
enum class MediaContainer { kMp4, kWebm };

/// An encoded video file, with or without sound, written through FFmpeg's libraries. Frames go
/// in one at a time; the sound follows them, so that it lasts exactly as long as the pictures.
/// Bit-exact mode: the same frames and sound give the same bytes.
class MediaFileWriter {
 public:
  /// Error naming the file when it cannot be created or the codecs cannot be opened (an FFmpeg
  /// build without libx264, say). Precondition: even sizes, fps in (0, 120].
  static Result<std::unique_ptr<MediaFileWriter>> Open(const std::filesystem::path& path,
                                                       MediaContainer container, int width,
                                                       int height, double fps,
                                                       const Soundtrack* sound);
  ~MediaFileWriter();
  MediaFileWriter(const MediaFileWriter&) = delete;
  MediaFileWriter& operator=(const MediaFileWriter&) = delete;

  /// Encodes one RGB frame of the size given to Open().
  Result<void> Add(const Image& frame);
  /// Flushes the encoders and writes the file's index. The file is complete only after this.
  Result<void> Finish();

 private:
  struct Impl;
  explicit MediaFileWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// One stream of a media file as its container and codec describe it.
struct MediaStream {
  enum class Kind { kVideo, kAudio, kOther } kind = Kind::kOther;
  std::string codec;      ///< FFmpeg's short name: "h264", "aac", "vp9", "opus", ...
  double duration = 0.0;  ///< s, from its packets' timestamps
  int width = 0, height = 0;
  int sample_rate = 0, channels = 0;
  int frames = 0;  ///< packets read (video: one per frame)
};

/// What a media file holds, read back by demuxing every packet (nothing is decoded).
Result<std::vector<MediaStream>> ProbeMedia(const std::filesystem::path& path);

/// The first audio stream of a media file, decoded and mixed down to mono: the check that the
/// sound a video carries is the music, where it should be.
Result<Soundtrack> DecodeSoundtrack(const std::filesystem::path& path);

}  // namespace odori::renders
