#pragma once

#include <filesystem>

#include "common/result.h"
#include "sim/robot/triangle_mesh.h"

namespace odori::robot {

/// Most vertices and triangles one mesh file may hold: beyond them a file is refused rather than
/// left to fill memory (NAO's finest meshes hold a few thousand).
inline constexpr std::size_t kMaxMeshVertices = 4u << 20;
inline constexpr std::size_t kMaxMeshTriangles = 4u << 20;

/// Reads a mesh file through Assimp: STL (binary and ASCII), COLLADA (.dae), Wavefront OBJ, and
/// whatever else Assimp reads. Every node's transform is applied and every polygon triangulated;
/// COLLADA's `<unit meter>` and `<up_axis>` are applied so that the file's up becomes +z (other
/// formats are taken as they are, z up). Normals are the file's, else smoothed across edges
/// under 60 degrees; a degenerate normal (STL writers leave zeros) becomes its triangle's. Each
/// material with a diffuse colour becomes a part of that colour (STL has none).
/// Error naming the file when it cannot be read, holds no triangles, or is over the limits above.
Result<TriangleMesh> ReadMeshFile(const std::filesystem::path& path);

}  // namespace odori::robot
