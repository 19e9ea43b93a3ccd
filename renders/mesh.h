#pragma once

#include <vector>

namespace odori::renders {

/// Interleaved position (xyz) and normal (xyz) triangles of a unit primitive.
struct Mesh {
  std::vector<float> vertices;  ///< 6 floats per vertex
  [[nodiscard]] int vertex_count() const { return static_cast<int>(vertices.size() / 6); }
};

/// A box with extents 1 centred on the origin.
Mesh UnitBox();
/// A cylinder of radius 1 and length 1 along z, centred on the origin, with caps.
Mesh UnitCylinder(int segments = 24);
/// A sphere of radius 1 centred on the origin.
Mesh UnitSphere(int slices = 20, int stacks = 12);

}  // namespace odori::renders
