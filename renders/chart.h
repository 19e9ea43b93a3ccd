#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/result.h"
#include "renders/image.h"

namespace odori::renders {

/// One line of a chart; points whose y is not finite leave a gap. A series without a name has
/// no legend entry.
struct ChartSeries {
  std::string name;
  std::array<std::uint8_t, 3> rgb{40, 90, 200};
  std::vector<double> x, y;
};

/// A vertical line across the plot (an event such as a fall), labelled.
struct ChartMarker {
  double x = 0.0;
  std::string label;
};

/// A line chart: axes with ticks, a legend, a dashed reference line at y = reference.
struct Chart {
  std::string title, x_label, y_label;
  std::vector<ChartSeries> series;
  std::vector<ChartMarker> markers;
  double reference = 0.0;
  int width = 960, height = 480;
};

/// Draws the chart. Error if it has no finite point to draw or a size below 320x200.
Result<Image> DrawChart(const Chart& chart);

}  // namespace odori::renders
