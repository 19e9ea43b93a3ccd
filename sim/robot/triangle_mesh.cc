#include "sim/robot/triangle_mesh.h"

#include <cmath>
#include <cstring>

namespace odori::robot {
namespace {

constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ull;
constexpr std::uint64_t kFnvPrime = 0x100000001b3ull;

std::uint64_t Fold(std::uint64_t h, const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) h = (h ^ p[i]) * kFnvPrime;
  return h;
}

}  // namespace

std::uint64_t MeshDigest(const TriangleMesh& mesh) {
  std::uint64_t h = kFnvOffset;
  const std::uint64_t sizes[3] = {mesh.vertices.size(), mesh.indices.size(), mesh.parts.size()};
  h = Fold(h, sizes, sizeof sizes);
  h = Fold(h, mesh.vertices.data(), mesh.vertices.size() * sizeof(float));
  h = Fold(h, mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t));
  for (const TriangleMesh::Part& part : mesh.parts) {
    const std::uint32_t range[2] = {part.first_index, part.index_count};
    h = Fold(h, range, sizeof range);
    const float colour[4] = {part.diffuse ? 1.0f : 0.0f, part.diffuse ? part.diffuse->x() : 0.0f,
                             part.diffuse ? part.diffuse->y() : 0.0f,
                             part.diffuse ? part.diffuse->z() : 0.0f};
    h = Fold(h, colour, sizeof colour);
  }
  return h;
}

void FinishMesh(TriangleMesh* mesh) {
  mesh->bounds.setEmpty();
  for (std::size_t i = 0; i < mesh->vertex_count(); ++i) mesh->bounds.extend(mesh->position(i));
  mesh->id = MeshDigest(*mesh);
}

bool MeshIsWellFormed(const TriangleMesh& mesh) {
  if (mesh.vertices.size() % 6 != 0 || mesh.indices.size() % 3 != 0) return false;
  for (float v : mesh.vertices)
    if (!std::isfinite(v)) return false;
  const std::size_t vertices = mesh.vertex_count();
  for (std::uint32_t i : mesh.indices)
    if (i >= vertices) return false;
  // Parts cover the indices once, in order, in whole triangles.
  std::size_t next = 0;
  for (const TriangleMesh::Part& part : mesh.parts) {
    if (part.first_index != next || part.index_count % 3 != 0) return false;
    next += part.index_count;
    if (next > mesh.indices.size()) return false;
    if (part.diffuse && !part.diffuse->allFinite()) return false;
  }
  return next == mesh.indices.size();
}

}  // namespace odori::robot
