#pragma once

#include <filesystem>
#include <string>

namespace odori::app {

/// Folder of the bundled data (robots, space configs, demonstrations): --data if given, else
/// $ODORI_DATA_DIR, else the source tree's data/ this binary was built from, else
/// <executable>/../share/odori. Empty if none exists.
std::filesystem::path FindDataDir(const std::string& override_dir);

}  // namespace odori::app
