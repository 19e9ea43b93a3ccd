// Line charts drawn with OpenCV's primitives onto odori's RGB images.
#include "renders/chart.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "common/text.h"

namespace odori::renders {
namespace {

constexpr int kLeft = 76, kRight = 24, kTop = 44, kBottom = 56;

// A round step (1, 2 or 5 times a power of ten) giving about `count` ticks over span.
double NiceStep(double span, int count) {
  const double raw = span / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * power) return m * power;
  return 10.0 * power;
}

cv::Scalar Color(const std::array<std::uint8_t, 3>& rgb) {
  return {double(rgb[0]), double(rgb[1]), double(rgb[2])};
}

void Text(cv::Mat& m, const std::string& s, cv::Point at, double scale = 0.45,
          cv::Scalar color = {50, 50, 50}) {
  cv::putText(m, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, 1, cv::LINE_AA);
}

int TextWidth(const std::string& s, double scale = 0.45) {
  int baseline = 0;
  return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width;
}

}  // namespace

Result<Image> DrawChart(const Chart& chart) {
  if (chart.width < 320 || chart.height < 200) return Fail("chart", "must be at least 320x200");
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = chart.reference,
         y1 = chart.reference;
  bool any = false;
  for (const ChartSeries& s : chart.series)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      any = true;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  if (!any) return Fail("chart '" + chart.title + "'", "has no finite point to draw");
  if (x1 <= x0) x1 = x0 + 1.0;
  const double pad = 0.06 * std::max(y1 - y0, 1e-9);
  y0 -= pad;
  y1 += pad;

  Image image;
  image.width = chart.width;
  image.height = chart.height;
  image.rgb.assign(static_cast<std::size_t>(image.width) * image.height * 3, 255);
  cv::Mat m(image.height, image.width, CV_8UC3, image.rgb.data());
  const int plot_w = image.width - kLeft - kRight, plot_h = image.height - kTop - kBottom;
  auto px = [&](double x) {
    return kLeft + static_cast<int>(std::lround((x - x0) / (x1 - x0) * plot_w));
  };
  auto py = [&](double y) {
    return kTop + static_cast<int>(std::lround((y1 - y) / (y1 - y0) * plot_h));
  };

  // Grid and ticks.
  const double xs = NiceStep(x1 - x0, 8), ys = NiceStep(y1 - y0, 6);
  for (double x = std::ceil(x0 / xs) * xs; x <= x1 + 1e-9; x += xs) {
    cv::line(m, {px(x), kTop}, {px(x), kTop + plot_h}, {235, 235, 235}, 1);
    const std::string label = FormatNumber(std::abs(x) < 1e-12 ? 0.0 : x);
    Text(m, label, {px(x) - TextWidth(label) / 2, kTop + plot_h + 18});
  }
  for (double y = std::ceil(y0 / ys) * ys; y <= y1 + 1e-9; y += ys) {
    cv::line(m, {kLeft, py(y)}, {kLeft + plot_w, py(y)}, {235, 235, 235}, 1);
    const std::string label = FormatNumber(std::abs(y) < 1e-12 ? 0.0 : y);
    Text(m, label, {kLeft - 8 - TextWidth(label), py(y) + 5});
  }
  cv::rectangle(m, {kLeft, kTop}, {kLeft + plot_w, kTop + plot_h}, {120, 120, 120}, 1);
  // Dashed reference line.
  for (int x = kLeft; x < kLeft + plot_w; x += 12)
    cv::line(m, {x, py(chart.reference)}, {std::min(x + 6, kLeft + plot_w), py(chart.reference)},
             {90, 90, 90}, 1);
  for (const ChartMarker& mk : chart.markers) {
    if (mk.x < x0 || mk.x > x1) continue;
    cv::line(m, {px(mk.x), kTop}, {px(mk.x), kTop + plot_h}, {200, 40, 40}, 2);
    Text(m, mk.label, {std::min(px(mk.x) + 6, kLeft + plot_w - TextWidth(mk.label)), kTop + 16},
         0.45, {200, 40, 40});
  }
  // Lines, broken where a point is missing.
  for (const ChartSeries& s : chart.series) {
    std::vector<cv::Point> run;
    auto flush = [&] {
      if (run.size() >= 2) cv::polylines(m, run, false, Color(s.rgb), 2, cv::LINE_AA);
      run.clear();
    };
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        flush();
        continue;
      }
      run.emplace_back(px(s.x[i]), py(std::clamp(s.y[i], y0, y1)));
    }
    flush();
  }
  // Title, axis labels, legend.
  Text(m, chart.title, {kLeft, 26}, 0.6, {20, 20, 20});
  Text(m, chart.x_label, {kLeft + plot_w / 2 - TextWidth(chart.x_label) / 2, image.height - 14});
  cv::Mat rotated;
  {
    const int w = TextWidth(chart.y_label) + 8;
    cv::Mat label(22, w, CV_8UC3, cv::Scalar(255, 255, 255));
    Text(label, chart.y_label, {4, 16});
    cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int top = std::max(0, kTop + plot_h / 2 - rotated.rows / 2);
    if (rotated.rows + top <= image.height && rotated.cols + 6 <= kLeft)
      rotated.copyTo(m(cv::Rect(6, top, rotated.cols, rotated.rows)));
  }
  int legend_x = kLeft + plot_w;
  for (auto it = chart.series.rbegin(); it != chart.series.rend(); ++it) {
    if (it->name.empty()) continue;  // a series that only annotates another
    legend_x -= TextWidth(it->name) + 36;
    cv::line(m, {legend_x, 22}, {legend_x + 22, 22}, Color(it->rgb), 3);
    Text(m, it->name, {legend_x + 28, 27});
  }
  return image;
}

}  // namespace odori::renders
