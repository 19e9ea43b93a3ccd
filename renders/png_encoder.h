#pragma once

#include <cstdint>
#include <vector>

#include "renders/image.h"

namespace odori::renders {

/// Encodes an RGB image as PNG quickly: each row with the Sub filter (rendered pictures are
/// mostly flat colour and smooth shading, which Sub turns into runs of zeros), compressed by
/// libdeflate at level 1. OpenCV's encoder (libpng's per-row filter search, then zlib) cost more
/// than drawing the picture; this is several times faster and about as small.
std::vector<std::uint8_t> EncodePngFast(const Image& image);

}  // namespace odori::renders
