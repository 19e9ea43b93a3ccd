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

}  // namespace odori::protocol
