#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/result.h"

namespace odori {

/// A number for messages: up to six significant digits ("0.514872", "-119.5", "1e-06").
inline std::string FormatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// The bytes of a file, or an Error "<path>: cannot open <what>".
inline Result<std::string> ReadTextFile(const std::filesystem::path& path,
                                        const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Fail(path.string(), "cannot open " + what);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Fail(path.string(), "cannot read " + what);
  return text.str();
}

}  // namespace odori
