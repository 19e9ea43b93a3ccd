#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"
#include "renders/image.h"

namespace odori::renders {

enum class ImageFormat { kPng, kJpeg, kWebp };

/// "png", "jpeg"/"jpg", "webp".
std::optional<ImageFormat> ParseImageFormat(std::string_view name);
/// The format a file name's extension asks for, if any.
std::optional<ImageFormat> FormatFromPath(const std::filesystem::path& path);

/// Encodes an image: PNG with odori's fast encoder (png_encoder.h), JPEG and WebP through
/// OpenCV at `quality` (1..100).
Result<std::vector<std::uint8_t>> EncodeImage(const Image& image, ImageFormat format,
                                              int quality = 90);
/// Decodes PNG/JPEG/WebP bytes (for tests and for reading renders back).
Result<Image> DecodeImage(const std::vector<std::uint8_t>& bytes);

/// Writes a band of text across the bottom of the image (element id, scores...).
void DrawCaption(Image* image, const std::string& text);
/// Writes a short label in the top-left corner (a view's name on a sheet).
void DrawLabel(Image* image, const std::string& text);

/// A contact sheet: cells of equal size in rows of `columns`, left to right, top to bottom, on the
/// background colour, with `gap` pixels between cells.
Image Grid(const std::vector<Image>& cells, int columns, int gap = 4);

}  // namespace odori::renders
