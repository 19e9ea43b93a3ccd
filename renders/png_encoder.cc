// PNG container (signature, IHDR, IDAT, IEND) around a zlib stream made by libdeflate; the only
// file that sees libdeflate.
#include "renders/png_encoder.h"

#include <libdeflate.h>

#include <array>
#include <cstring>
#include <memory>

#include "common/check.h"

namespace odori::renders {
namespace {

void PutU32(std::vector<std::uint8_t>* out, std::uint32_t v) {
  out->push_back(static_cast<std::uint8_t>(v >> 24));
  out->push_back(static_cast<std::uint8_t>(v >> 16));
  out->push_back(static_cast<std::uint8_t>(v >> 8));
  out->push_back(static_cast<std::uint8_t>(v));
}

// A chunk: length, type, data, CRC of type and data.
void PutChunk(std::vector<std::uint8_t>* out, const char type[4], const std::uint8_t* data,
              std::size_t size) {
  PutU32(out, static_cast<std::uint32_t>(size));
  const std::size_t type_at = out->size();
  out->insert(out->end(), type, type + 4);
  out->insert(out->end(), data, data + size);
  PutU32(out, libdeflate_crc32(0, out->data() + type_at, size + 4));
}

}  // namespace

std::vector<std::uint8_t> EncodePngFast(const Image& image) {
  const int w = image.width, h = image.height;
  const std::size_t stride = static_cast<std::size_t>(w) * 3;
  ODORI_CHECK(w > 0 && h > 0 && image.rgb.size() == stride * h);

  // Filtered scanlines: a filter-type byte (1 = Sub) then each byte minus the one 3 to its left.
  // Buffers are kept per thread: fresh megabyte allocations cost page faults every picture.
  thread_local std::vector<std::uint8_t> raw;
  thread_local std::vector<std::uint8_t> compressed;
  raw.resize((stride + 1) * h);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = image.rgb.data() + stride * y;
    std::uint8_t* dst = raw.data() + (stride + 1) * y;
    dst[0] = 1;
    std::memcpy(dst + 1, src, 3);
    for (std::size_t i = 3; i < stride; ++i)
      dst[1 + i] = static_cast<std::uint8_t>(src[i] - src[i - 3]);
  }

  // Level 1: libdeflate's fastest, about as small as zlib's level 1 at a fraction of the time.
  struct Free {
    void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
  };
  thread_local std::unique_ptr<libdeflate_compressor, Free> compressor(
      libdeflate_alloc_compressor(1));
  ODORI_CHECK(compressor != nullptr);
  compressed.resize(libdeflate_zlib_compress_bound(compressor.get(), raw.size()));
  const std::size_t size = libdeflate_zlib_compress(compressor.get(), raw.data(), raw.size(),
                                                    compressed.data(), compressed.size());
  ODORI_CHECK(size > 0);

  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  out.reserve(size + 64);
  std::array<std::uint8_t, 13> ihdr{};
  std::vector<std::uint8_t> header;
  PutU32(&header, static_cast<std::uint32_t>(w));
  PutU32(&header, static_cast<std::uint32_t>(h));
  header.insert(header.end(),
                {8, 2, 0, 0, 0});  // 8-bit, truecolour, deflate, adaptive, no interlace
  std::memcpy(ihdr.data(), header.data(), ihdr.size());
  PutChunk(&out, "IHDR", ihdr.data(), ihdr.size());
  PutChunk(&out, "IDAT", compressed.data(), size);
  PutChunk(&out, "IEND", nullptr, 0);
  return out;
}

}  // namespace odori::renders
