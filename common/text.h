#pragma once

#include <cstdio>
#include <string>

namespace odori {

/// A number for messages: up to six significant digits ("0.514872", "-119.5", "1e-06").
inline std::string FormatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace odori
