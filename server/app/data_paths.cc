#include "server/app/data_paths.h"

#include <cstdlib>
#include <system_error>

namespace odori::app {

std::filesystem::path FindDataDir(const std::string& override_dir) {
  std::error_code ec;
  auto usable = [&](const std::filesystem::path& p) {
    return !p.empty() && std::filesystem::is_directory(p / "spaces", ec);
  };
  if (!override_dir.empty()) return override_dir;
  if (const char* env = std::getenv("ODORI_DATA_DIR"); env && usable(env)) return env;
#ifdef ODORI_SOURCE_DATA_DIR
  if (usable(ODORI_SOURCE_DATA_DIR)) return ODORI_SOURCE_DATA_DIR;
#endif
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec && usable(exe.parent_path() / "../share/odori"))
    return exe.parent_path() / "../share/odori";
  return {};
}

}  // namespace odori::app
