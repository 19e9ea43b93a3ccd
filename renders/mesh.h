#pragma once

#include <vector>

namespace odori::renders {

/// An indexed triangle mesh of a unit primitive: interleaved position (xyz) and normal (xyz),
/// and three indices per triangle. Shared vertices are shaded once.
struct Mesh {
  std::vector<float> vertices;  ///< 6 floats per vertex
  std::vector<unsigned> indices;
  [[nodiscard]] int vertex_count() const { return static_cast<int>(vertices.size() / 6); }
};

/// A box with extents 1 centred on the origin.
Mesh UnitBox();
/// A cylinder of radius 1 and length 1 along z, centred on the origin, with caps.
Mesh UnitCylinder(int segments = 20);
/// A sphere of radius 1 centred on the origin.
Mesh UnitSphere(int slices = 18, int stacks = 10);

}  // namespace odori::renders
