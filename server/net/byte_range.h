#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace odori::net {

/// What a request's Range header asks of a body of `size` bytes (RFC 9110 section 14): all of
/// it (no header, a header in another unit, several ranges or one that does not parse: all
/// are answered with the whole body, which the RFC allows), one part of it, or nothing that
/// exists (416).
struct ByteRange {
  enum class Kind { kWhole, kPart, kUnsatisfiable } kind = Kind::kWhole;
  std::size_t first = 0, last = 0;  ///< the part's first and last byte, inclusive

  /// Its Content-Range value: "bytes 0-99/1000", or "bytes */1000" when unsatisfiable.
  [[nodiscard]] std::string ContentRange(std::size_t size) const;
};

/// Reads "bytes=first-last", "bytes=first-" or "bytes=-suffix" against a body of `size`.
ByteRange ParseByteRange(std::string_view header, std::size_t size);

}  // namespace odori::net
