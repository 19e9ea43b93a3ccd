#pragma once
// What client frames' identifiers and scores must be (docs/PROTOCOL.md), in one place for both
// readers of score.submit: the general one (codec.cc) and the plain one (plain_score_frame.cc).

#include <algorithm>
#include <cstddef>
#include <string_view>

namespace odori::protocol {

inline constexpr std::size_t kMaxIdLength = 64;
inline constexpr std::size_t kMaxCriteria = 8;
inline constexpr std::size_t kMaxCriterionName = 64;
inline constexpr std::size_t kMaxCriterionDescription = 500;
inline constexpr int kMaxScore = 100;
inline constexpr std::size_t kMaxComment = 2000;

inline bool IsIdChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
         c == '_' || c == '.' || c == ':';
}

/// 1 to kMaxIdLength letters, digits and - _ . :
inline bool IsIdentifier(std::string_view s) {
  return !s.empty() && s.size() <= kMaxIdLength && std::all_of(s.begin(), s.end(), IsIdChar);
}

inline constexpr std::size_t kMaxMusicName = 128;

/// A sound file's name inside the server's music folder, never a path: up to kMaxMusicName
/// letters, digits and - _ . (not starting with '.'), ending .wav, .mp3, .flac or .ogg (any case).
inline bool IsMusicFileName(std::string_view s) {
  if (s.empty() || s.size() > kMaxMusicName || s.front() == '.') return false;
  for (char c : s)
    if (!(IsIdChar(c) && c != ':')) return false;
  const std::size_t dot = s.rfind('.');
  if (dot == std::string_view::npos) return false;
  std::string_view ext = s.substr(dot + 1);
  auto is = [&](std::string_view want) {
    return ext.size() == want.size() && std::equal(ext.begin(), ext.end(), want.begin(),
                                                   [](char a, char b) { return (a | 0x20) == b; });
  };
  return is("wav") || is("mp3") || is("flac") || is("ogg");
}

}  // namespace odori::protocol
