// The only file that sees OpenCV: encoding, decoding and 2-D drawing on rendered images.
#include "renders/image_io.h"

#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/file_io.h"
#include "renders/png_encoder.h"

namespace odori::renders {
namespace {

// A view of our RGB pixels as an OpenCV matrix (no copy).
cv::Mat AsMat(Image* image) {
  return cv::Mat(image->height, image->width, CV_8UC3, image->rgb.data());
}

}  // namespace

std::optional<ImageFormat> ParseImageFormat(std::string_view name) {
  if (name == "png") return ImageFormat::kPng;
  if (name == "jpeg" || name == "jpg") return ImageFormat::kJpeg;
  if (name == "webp") return ImageFormat::kWebp;
  return std::nullopt;
}

std::optional<ImageFormat> FormatFromPath(const std::filesystem::path& path) {
  return ParseImageFormat(LowercaseExtension(path));
}

Result<std::vector<std::uint8_t>> EncodeImage(const Image& image, ImageFormat format, int quality) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    return Fail("image", "has no pixels to encode");
  if (format == ImageFormat::kPng) return EncodePngFast(image);
  cv::Mat bgr;
  // cvtColor reads through a Mat header; the pixels are not modified.
  const cv::Mat rgb(image.height, image.width, CV_8UC3,
                    const_cast<std::uint8_t*>(image.rgb.data()));
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<int> params;
  const char* ext = ".jpg";
  switch (format) {
    case ImageFormat::kPng:
      break;
    case ImageFormat::kJpeg:
      params = {cv::IMWRITE_JPEG_QUALITY, quality};
      break;
    case ImageFormat::kWebp:
      ext = ".webp";
      params = {cv::IMWRITE_WEBP_QUALITY, quality};
      break;
  }
  std::vector<std::uint8_t> bytes;
  try {
    if (!cv::imencode(ext, bgr, bytes, params))
      return Fail("image", std::string("cannot encode as ") + ext);
  } catch (const cv::Exception& e) {
    return Fail("image", std::string("cannot encode as ") + ext + ": " + e.what());
  }
  return bytes;
}

Result<Image> DecodeImage(const std::vector<std::uint8_t>& bytes) {
  cv::Mat bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
  if (bgr.empty()) return Fail("image", "cannot decode");
  Image image;
  image.width = bgr.cols;
  image.height = bgr.rows;
  image.rgb.resize(static_cast<std::size_t>(bgr.cols) * bgr.rows * 3);
  cv::Mat rgb = AsMat(&image);
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return image;
}

void DrawCaption(Image* image, const std::string& text) {
  if (text.empty()) return;
  cv::Mat m = AsMat(image);
  double scale = std::max(0.4, image->height / 900.0);
  int baseline = 0;
  cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  // Long captions shrink to fit the width.
  if (size.width > image->width - 16) {
    scale *= static_cast<double>(image->width - 16) / size.width;
    size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  }
  const int band = size.height + baseline + 12;
  cv::Mat strip = m(cv::Rect(0, image->height - band, image->width, band));
  strip = strip * 0.35 + cv::Scalar(255, 255, 255) * 0.65;
  cv::putText(m, text, cv::Point(8, image->height - baseline - 6), cv::FONT_HERSHEY_SIMPLEX, scale,
              cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
}

void DrawLabel(Image* image, const std::string& text) {
  cv::Mat m = AsMat(image);
  const double scale = std::max(0.4, image->height / 900.0);
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  cv::putText(m, text, cv::Point(8, size.height + 8), cv::FONT_HERSHEY_SIMPLEX, scale,
              cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
}

Image Grid(const std::vector<Image>& cells, int columns, int gap) {
  Image out;
  if (cells.empty() || columns < 1) return out;
  const int cw = cells[0].width, ch = cells[0].height;
  const int rows = (static_cast<int>(cells.size()) + columns - 1) / columns;
  const int cols = std::min(columns, static_cast<int>(cells.size()));
  out.width = cols * cw + (cols + 1) * gap;
  out.height = rows * ch + (rows + 1) * gap;
  out.rgb.assign(static_cast<std::size_t>(out.width) * out.height * 3, 230);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const int x0 = gap + static_cast<int>(i % cols) * (cw + gap);
    const int y0 = gap + static_cast<int>(i / cols) * (ch + gap);
    for (int y = 0; y < ch && y < cells[i].height; ++y)
      std::copy_n(cells[i].rgb.data() + static_cast<std::size_t>(y) * cells[i].width * 3,
                  std::min(cw, cells[i].width) * 3,
                  out.rgb.data() + (static_cast<std::size_t>(y0 + y) * out.width + x0) * 3);
  }
  return out;
}

}  // namespace odori::renders
