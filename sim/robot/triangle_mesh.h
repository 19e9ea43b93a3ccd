#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace odori::robot {

/// The triangles of one mesh file, ready to draw or to wrap in a hull: in the file's own frame,
/// in metres, z up (the file's units and up axis already applied; the URDF's `scale` is not).
/// Immutable once made and shared by every link and model that uses the file.
struct TriangleMesh {
  /// A run of triangles sharing one material of the file.
  struct Part {
    std::uint32_t first_index = 0;  ///< into `indices`
    std::uint32_t index_count = 0;  ///< a multiple of 3
    /// The material's diffuse colour (RGB, 0..1), if the file gives one.
    std::optional<Eigen::Vector3f> diffuse;
  };

  /// Interleaved position (xyz, m) and unit normal (xyz) of each vertex: 6 floats a vertex.
  std::vector<float> vertices;
  /// Three vertex indices a triangle.
  std::vector<std::uint32_t> indices;
  /// Together they cover `indices` once, in order.
  std::vector<Part> parts;
  /// Bounding box of the vertices (m).
  Eigen::AlignedBox3f bounds;
  /// The content's digest (MeshDigest): meshes with the same triangles and colours have the same
  /// id, so a renderer or a worker process holds each once.
  std::uint64_t id = 0;
  /// The file it was read from, for messages.
  std::string source;

  [[nodiscard]] std::size_t vertex_count() const { return vertices.size() / 6; }
  [[nodiscard]] std::size_t triangle_count() const { return indices.size() / 3; }
  /// Bytes of vertex and index data (what a renderer uploads).
  [[nodiscard]] std::size_t byte_size() const {
    return vertices.size() * sizeof(float) + indices.size() * sizeof(std::uint32_t);
  }
  /// Position of vertex i (m).
  [[nodiscard]] Eigen::Vector3f position(std::size_t i) const {
    return Eigen::Vector3f::Map(vertices.data() + 6 * i);
  }
};

/// A 64-bit digest of the vertices, indices and parts (FNV-1a over their bytes).
std::uint64_t MeshDigest(const TriangleMesh& mesh);

/// Fills in `bounds` and `id` from the vertices, indices and parts.
void FinishMesh(TriangleMesh* mesh);

/// Whether the mesh is consistent: whole vertices and triangles, every index in range, parts
/// covering the indices in order, finite numbers. What a reader checks before trusting one.
bool MeshIsWellFormed(const TriangleMesh& mesh);

}  // namespace odori::robot
