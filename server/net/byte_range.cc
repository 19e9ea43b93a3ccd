#include "server/net/byte_range.h"

#include <charconv>
#include <cstdint>
#include <optional>

namespace odori::net {
namespace {

std::optional<std::size_t> Number(std::string_view s) {
  std::size_t value = 0;
  if (s.empty()) return std::nullopt;
  const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (error != std::errc{} || end != s.data() + s.size()) return std::nullopt;
  return value;
}

}  // namespace

std::string ByteRange::ContentRange(std::size_t size) const {
  if (kind == Kind::kUnsatisfiable) return "bytes */" + std::to_string(size);
  return "bytes " + std::to_string(first) + "-" + std::to_string(last) + "/" + std::to_string(size);
}

ByteRange ParseByteRange(std::string_view header, std::size_t size) {
  constexpr std::string_view kUnit = "bytes=";
  ByteRange whole;
  if (header.substr(0, kUnit.size()) != kUnit) return whole;
  const std::string_view spec = header.substr(kUnit.size());
  const std::size_t dash = spec.find('-');
  if (dash == std::string_view::npos || spec.find(',') != std::string_view::npos) return whole;
  const std::string_view from = spec.substr(0, dash), to = spec.substr(dash + 1);
  ByteRange part{ByteRange::Kind::kPart, 0, 0};
  const ByteRange none{ByteRange::Kind::kUnsatisfiable, 0, 0};
  if (from.empty()) {
    // The last `to` bytes.
    const auto suffix = Number(to);
    if (!suffix) return whole;
    if (*suffix == 0 || size == 0) return none;
    part.first = *suffix >= size ? 0 : size - *suffix;
    part.last = size - 1;
    return part;
  }
  const auto first = Number(from);
  if (!first) return whole;
  const auto last = to.empty() ? std::optional<std::size_t>(SIZE_MAX) : Number(to);
  if (!last || *last < *first) return whole;
  if (*first >= size) return none;
  part.first = *first;
  part.last = std::min(*last, size - 1);
  return part;
}

}  // namespace odori::net
