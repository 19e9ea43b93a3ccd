#pragma once

#include <unistd.h>

#include <filesystem>
#include <cctype>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include "common/result.h"

namespace odori {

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

/// A file name's extension without the dot, in lower case ("PNG" and "png" alike): "png".
inline std::string LowercaseExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

/// Writes bytes through a temporary file in the same folder and a rename, so that a failure
/// never leaves a half-written file and readers see the old or the new file, whole.
/// Error names the path (missing or unwritable folder, full disk).
inline Result<void> WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path tmp = path.string() + ".tmp-" + std::to_string(getpid());
  std::error_code ec;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Fail(path.string(), "cannot write (is the folder there and writable?)");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(tmp, ec);
      return Fail(path.string(), "write failed (disk full?)");
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return Fail(path.string(), "cannot replace the file: " + ec.message());
  }
  return {};
}

}  // namespace odori
