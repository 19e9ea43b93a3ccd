#include "server/service/music_library.h"

#include "protocol/field_rules.h"
#include "server/observe/audio.h"
#include "server/observe/beat_tracker.h"

namespace odori::service {

Result<std::shared_ptr<const Song>> MusicLibrary::Open(const std::string& name) {
  const std::string where = "routines.music " + name;
  if (!protocol::IsMusicFileName(name))
    return Error{where,
                 "is not a sound file's name (letters, digits and - _ ., no folders, "
                 "ending .wav, .mp3, .flac or .ogg)"};
  {
    std::lock_guard lock(mutex_);
    if (auto it = songs_.find(name); it != songs_.end()) return it->second;
  }
  if (folder_.empty())
    return Error{where, "this server has no music folder (odori serve --music-dir)"};
  const std::filesystem::path file = folder_ / name;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    return Error{where, "is not in the server's music folder " + folder_.string()};
  // Read and listened to outside the lock: a long song takes a moment.
  auto audio = observe::LoadAudio(file);
  if (!audio.ok()) return Error{where, audio.error().ToString()};
  auto beats = observe::TrackBeats(*audio);
  if (!beats.ok()) return Error{where, beats.error().ToString()};
  auto song = std::make_shared<Song>();
  song->name = name;
  song->beats = beats->times;
  song->bpm = beats->bpm;
  song->sound.rate = audio->rate;
  song->sound.samples = std::move(audio->samples);
  std::lock_guard lock(mutex_);
  return songs_.try_emplace(name, std::move(song)).first->second;
}

}  // namespace odori::service
