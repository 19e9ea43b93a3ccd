#include "renders/mesh.h"

#include <cmath>
#include <numbers>

namespace odori::renders {
namespace {

void Push(Mesh* m, float px, float py, float pz, float nx, float ny, float nz) {
  m->vertices.insert(m->vertices.end(), {px, py, pz, nx, ny, nz});
}

}  // namespace

Mesh UnitBox() {
  Mesh m;
  // Each face: normal axis a with sign s; the two other axes span it.
  for (int a = 0; a < 3; ++a) {
    for (float s : {-1.0f, 1.0f}) {
      const int u = (a + 1) % 3, v = (a + 2) % 3;
      float corners[4][3];
      const float du[4] = {-1, 1, 1, -1}, dv[4] = {-1, -1, 1, 1};
      for (int c = 0; c < 4; ++c) {
        corners[c][a] = 0.5f * s;
        corners[c][u] = 0.5f * du[c];
        corners[c][v] = 0.5f * dv[c] * s;  // keeps counter-clockwise winding seen from outside
      }
      float n[3] = {0, 0, 0};
      n[a] = s;
      for (int idx : {0, 1, 2, 0, 2, 3})
        Push(&m, corners[idx][0], corners[idx][1], corners[idx][2], n[0], n[1], n[2]);
    }
  }
  return m;
}

Mesh UnitCylinder(int segments) {
  Mesh m;
  const auto step = static_cast<float>(2.0 * std::numbers::pi / segments);
  for (int i = 0; i < segments; ++i) {
    const float a0 = step * static_cast<float>(i), a1 = step * static_cast<float>(i + 1);
    const float c0 = std::cos(a0), s0 = std::sin(a0), c1 = std::cos(a1), s1 = std::sin(a1);
    // Side quad with smooth normals.
    Push(&m, c0, s0, -0.5f, c0, s0, 0);
    Push(&m, c1, s1, -0.5f, c1, s1, 0);
    Push(&m, c1, s1, 0.5f, c1, s1, 0);
    Push(&m, c0, s0, -0.5f, c0, s0, 0);
    Push(&m, c1, s1, 0.5f, c1, s1, 0);
    Push(&m, c0, s0, 0.5f, c0, s0, 0);
    // Caps.
    Push(&m, 0, 0, 0.5f, 0, 0, 1);
    Push(&m, c0, s0, 0.5f, 0, 0, 1);
    Push(&m, c1, s1, 0.5f, 0, 0, 1);
    Push(&m, 0, 0, -0.5f, 0, 0, -1);
    Push(&m, c1, s1, -0.5f, 0, 0, -1);
    Push(&m, c0, s0, -0.5f, 0, 0, -1);
  }
  return m;
}

Mesh UnitSphere(int slices, int stacks) {
  Mesh m;
  auto point = [&](int i, int j, float* p) {
    const double theta = std::numbers::pi * j / stacks;  // from +z down
    const double phi = 2.0 * std::numbers::pi * i / slices;
    p[0] = static_cast<float>(std::sin(theta) * std::cos(phi));
    p[1] = static_cast<float>(std::sin(theta) * std::sin(phi));
    p[2] = static_cast<float>(std::cos(theta));
  };
  for (int j = 0; j < stacks; ++j) {
    for (int i = 0; i < slices; ++i) {
      float a[3], b[3], c[3], d[3];
      point(i, j, a);
      point(i + 1, j, b);
      point(i + 1, j + 1, c);
      point(i, j + 1, d);
      for (const float* p : {a, d, c, a, c, b}) Push(&m, p[0], p[1], p[2], p[0], p[1], p[2]);
    }
  }
  return m;
}

}  // namespace odori::renders
