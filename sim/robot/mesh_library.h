#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>

#include "common/result.h"
#include "sim/robot/triangle_mesh.h"

namespace odori::robot {

/// Mesh files read once and shared: every link and every model that uses a file gets the same
/// immutable TriangleMesh while any of them holds it. Keyed by the file's canonical path, size
/// and modification time, so that a file changed on disk is read again. Holds only weak
/// references: a mesh no model uses any more is freed. Thread-safe.
class MeshLibrary {
 public:
  /// The mesh in that file, read now or shared from an earlier read. Error naming the file when
  /// it is not there or cannot be read (see ReadMeshFile).
  Result<std::shared_ptr<const TriangleMesh>> Get(const std::filesystem::path& path);

  /// Files read from disk so far (not counting meshes shared from an earlier read).
  [[nodiscard]] std::uint64_t reads() const;

 private:
  using Key = std::tuple<std::string, std::uintmax_t, std::int64_t>;  // path, size, mtime
  mutable std::mutex mutex_;
  std::map<Key, std::weak_ptr<const TriangleMesh>> meshes_;
  std::uint64_t reads_ = 0;
};

/// The library every URDF load uses unless it is given one: meshes shared across the models of
/// one process.
MeshLibrary& SharedMeshLibrary();

}  // namespace odori::robot
