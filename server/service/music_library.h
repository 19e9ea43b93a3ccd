#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "common/result.h"
#include "renders/media_file.h"

namespace odori::service {

/// A song of the server's music folder, read and listened to once.
struct Song {
  std::string name;           ///< its file name in the folder
  std::vector<double> beats;  ///< s, tracked in it as `odori play --music` tracks them
  double bpm = 0.0;
  renders::Soundtrack sound;  ///< mono, `start` 0
};

/// The sound files routine sessions may dance to: those of one folder, named by file name only
/// (protocol::IsMusicFileName), never a path from a client. Songs read once are kept (a few
/// minutes of mono floats each) for the videos that carry them. Thread-safe.
class MusicLibrary {
 public:
  /// `folder` may be empty or missing: then every song is refused, saying so.
  explicit MusicLibrary(std::filesystem::path folder) : folder_(std::move(folder)) {}

  /// The song `name`, read and its beats tracked on first use. Error naming the file when the
  /// name is not a file name, the folder has no such file, or it is not sound one can find
  /// beats in.
  Result<std::shared_ptr<const Song>> Open(const std::string& name);

  [[nodiscard]] const std::filesystem::path& folder() const { return folder_; }

 private:
  std::filesystem::path folder_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const Song>> songs_;
};

}  // namespace odori::service
