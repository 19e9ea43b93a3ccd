#include "renders/mesh.h"

#include <cmath>
#include <numbers>

namespace odori::renders {
namespace {

unsigned Push(Mesh* m, float px, float py, float pz, float nx, float ny, float nz) {
  m->vertices.insert(m->vertices.end(), {px, py, pz, nx, ny, nz});
  return static_cast<unsigned>(m->vertices.size() / 6 - 1);
}

void Triangle(Mesh* m, unsigned a, unsigned b, unsigned c) {
  m->indices.insert(m->indices.end(), {a, b, c});
}

}  // namespace

Mesh UnitBox() {
  Mesh m;
  // Each face has its own four vertices, so that normals stay flat.
  for (int a = 0; a < 3; ++a) {
    for (float s : {-1.0f, 1.0f}) {
      const int u = (a + 1) % 3, v = (a + 2) % 3;
      const float du[4] = {-1, 1, 1, -1}, dv[4] = {-1, -1, 1, 1};
      unsigned first = 0;
      for (int c = 0; c < 4; ++c) {
        float p[3], n[3] = {0, 0, 0};
        p[a] = 0.5f * s;
        p[u] = 0.5f * du[c];
        p[v] = 0.5f * dv[c] * s;
        n[a] = s;
        const unsigned i = Push(&m, p[0], p[1], p[2], n[0], n[1], n[2]);
        if (c == 0) first = i;
      }
      Triangle(&m, first, first + 1, first + 2);
      Triangle(&m, first, first + 2, first + 3);
    }
  }
  return m;
}

Mesh UnitCylinder(int segments) {
  Mesh m;
  const auto step = static_cast<float>(2.0 * std::numbers::pi / segments);
  // Side: a ring at each end with radial normals.
  for (int i = 0; i <= segments; ++i) {
    const float c = std::cos(step * static_cast<float>(i)),
                s = std::sin(step * static_cast<float>(i));
    Push(&m, c, s, -0.5f, c, s, 0);
    Push(&m, c, s, 0.5f, c, s, 0);
  }
  for (int i = 0; i < segments; ++i) {
    const auto b = static_cast<unsigned>(2 * i);
    Triangle(&m, b, b + 2, b + 3);
    Triangle(&m, b, b + 3, b + 1);
  }
  // Caps: a centre and a ring each, with axial normals.
  for (float z : {-0.5f, 0.5f}) {
    const float n = z > 0 ? 1.0f : -1.0f;
    const unsigned centre = Push(&m, 0, 0, z, 0, 0, n);
    for (int i = 0; i <= segments; ++i)
      Push(&m, std::cos(step * static_cast<float>(i)), std::sin(step * static_cast<float>(i)), z, 0,
           0, n);
    for (int i = 0; i < segments; ++i) Triangle(&m, centre, centre + 1 + i, centre + 2 + i);
  }
  return m;
}

Mesh UnitSphere(int slices, int stacks) {
  Mesh m;
  for (int j = 0; j <= stacks; ++j) {
    const double theta = std::numbers::pi * j / stacks;  // from +z down
    for (int i = 0; i <= slices; ++i) {
      const double phi = 2.0 * std::numbers::pi * i / slices;
      const auto x = static_cast<float>(std::sin(theta) * std::cos(phi));
      const auto y = static_cast<float>(std::sin(theta) * std::sin(phi));
      const auto z = static_cast<float>(std::cos(theta));
      Push(&m, x, y, z, x, y, z);
    }
  }
  const auto row = static_cast<unsigned>(slices + 1);
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const unsigned a = j * row + i, b = a + 1, c = a + row, d = c + 1;
      Triangle(&m, a, c, d);
      Triangle(&m, a, d, b);
    }
  return m;
}

}  // namespace odori::renders
