#pragma once

#include <cstdint>
#include <vector>

namespace odori::renders {

/// An 8-bit RGB picture, top row first (already flipped from GL's bottom-up order).
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3 bytes

  [[nodiscard]] const std::uint8_t* pixel(int x, int y) const {
    return rgb.data() + (static_cast<std::size_t>(y) * width + x) * 3;
  }
};

}  // namespace odori::renders
