#include "sim/robot/mesh_library.h"

#include "sim/robot/mesh_file.h"

namespace odori::robot {

Result<std::shared_ptr<const TriangleMesh>> MeshLibrary::Get(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::canonical(path, ec);
  if (ec || !std::filesystem::is_regular_file(canonical, ec))
    return Fail(path.string(), "no such mesh file");
  const std::uintmax_t size = std::filesystem::file_size(canonical, ec);
  const auto modified = std::filesystem::last_write_time(canonical, ec);
  const Key key{canonical.string(), ec ? 0 : size,
                ec ? 0 : static_cast<std::int64_t>(modified.time_since_epoch().count())};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = meshes_.find(key); it != meshes_.end())
      if (auto held = it->second.lock()) return held;
  }
  // Read outside the lock: other files load meanwhile. Two threads reading the same new file
  // both read it; the first to finish is the one kept.
  auto read = ReadMeshFile(canonical);
  if (!read.ok()) return Fail(path.string(), read.error().message);
  auto mesh = std::make_shared<const TriangleMesh>(std::move(*read));
  std::lock_guard<std::mutex> lock(mutex_);
  ++reads_;
  std::weak_ptr<const TriangleMesh>& slot = meshes_[key];
  if (auto held = slot.lock()) return held;
  slot = mesh;
  // Forget the files no model holds any more.
  for (auto it = meshes_.begin(); it != meshes_.end();)
    it = it->second.expired() ? meshes_.erase(it) : std::next(it);
  return std::shared_ptr<const TriangleMesh>(std::move(mesh));
}

std::uint64_t MeshLibrary::reads() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reads_;
}

MeshLibrary& SharedMeshLibrary() {
  static MeshLibrary library;
  return library;
}

}  // namespace odori::robot
