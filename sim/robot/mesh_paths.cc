#include "sim/robot/mesh_paths.h"

#include <cstdlib>

namespace odori::robot {
namespace {

constexpr std::string_view kPackage = "package://";
constexpr std::string_view kFile = "file://";

}  // namespace

std::vector<std::filesystem::path> RosPackagePath() {
  std::vector<std::filesystem::path> roots;
  const char* env = std::getenv("ROS_PACKAGE_PATH");
  if (!env) return roots;
  std::string_view rest = env;
  while (!rest.empty()) {
    const std::size_t colon = rest.find(':');
    const std::string_view entry = rest.substr(0, colon);
    if (!entry.empty()) roots.emplace_back(std::string(entry));
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  return roots;
}

std::optional<std::string> PackageOf(std::string_view filename) {
  if (!filename.starts_with(kPackage)) return std::nullopt;
  filename.remove_prefix(kPackage.size());
  return std::string(filename.substr(0, filename.find('/')));
}

std::vector<std::filesystem::path> MeshCandidates(
    std::string_view filename, const std::filesystem::path& urdf_dir,
    const std::vector<std::filesystem::path>& package_roots,
    const std::vector<std::filesystem::path>& mesh_folders) {
  std::vector<std::filesystem::path> out;
  if (filename.starts_with(kPackage)) {
    std::string_view name = filename.substr(kPackage.size());
    const std::size_t slash = name.find('/');
    if (slash == std::string_view::npos || slash == 0 || slash + 1 == name.size()) return out;
    const std::string package(name.substr(0, slash));
    const std::filesystem::path rest{std::string(name.substr(slash + 1))};
    if (rest.is_absolute()) return out;
    for (const std::filesystem::path& root : package_roots) {
      // A root that is the package folder itself, or one that holds it.
      const std::filesystem::path tidy = root.lexically_normal();
      const std::filesystem::path last =
          tidy.has_filename() ? tidy.filename() : tidy.parent_path().filename();
      if (last == package) out.push_back(root / rest);
      out.push_back(root / package / rest);
    }
    out.push_back(urdf_dir / rest);
    return out;
  }
  std::string_view name = filename;
  if (name.starts_with(kFile)) {
    name.remove_prefix(kFile.size());
  } else if (name.find("://") != std::string_view::npos) {
    return out;  // a scheme odori does not fetch
  }
  if (name.empty()) return out;
  const std::filesystem::path p{std::string(name)};
  if (p.is_absolute()) return {p};
  out.push_back(urdf_dir / p);
  for (const std::filesystem::path& folder : mesh_folders) out.push_back(folder / p);
  return out;
}

}  // namespace odori::robot
