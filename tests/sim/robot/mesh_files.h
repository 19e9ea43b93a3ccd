#pragma once

// Mesh files written by tests: an axis-aligned box as ASCII STL, binary STL, OBJ (with a
// material) and COLLADA (with a unit and an up axis), and a scratch folder for them.

#include <unistd.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace odori::robot::testing {

/// A fresh folder under the system's temporary one, removed with the object.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("odori-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  /// Writes a file (creating its folders) and returns its path.
  std::filesystem::path Write(const std::string& relative, const std::string& bytes) const {
    const std::filesystem::path p = path_ / relative;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }

 private:
  std::filesystem::path path_;
};

/// The 12 triangles of the box [lo, hi], outward winding, as corner triples.
inline std::vector<std::array<Eigen::Vector3d, 3>> BoxTriangles(const Eigen::Vector3d& lo,
                                                                const Eigen::Vector3d& hi) {
  auto corner = [&](int k) {
    return Eigen::Vector3d(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(),
                           k & 4 ? hi.z() : lo.z());
  };
  // Each face as four corners counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<std::array<Eigen::Vector3d, 3>> out;
  for (const auto& f : faces) {
    out.push_back({corner(f[0]), corner(f[1]), corner(f[2])});
    out.push_back({corner(f[0]), corner(f[2]), corner(f[3])});
  }
  return out;
}

/// ASCII STL of the box, with zero facet normals as some writers leave them.
inline std::string AsciiStlBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::ostringstream s;
  s << "solid box\n";
  for (const auto& t : BoxTriangles(lo, hi)) {
    s << " facet normal 0 0 0\n  outer loop\n";
    for (const auto& v : t) s << "   vertex " << v.x() << ' ' << v.y() << ' ' << v.z() << "\n";
    s << "  endloop\n endfacet\n";
  }
  s << "endsolid box\n";
  return s.str();
}

/// Binary STL of the box.
inline std::string BinaryStlBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::string out(80, '\0');
  auto put = [&](const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); };
  const auto triangles = BoxTriangles(lo, hi);
  const auto count = static_cast<std::uint32_t>(triangles.size());
  put(&count, 4);
  for (const auto& t : triangles) {
    const Eigen::Vector3f n = (t[1] - t[0]).cross(t[2] - t[0]).normalized().cast<float>();
    put(n.data(), 12);
    for (const auto& v : t) {
      const Eigen::Vector3f f = v.cast<float>();
      put(f.data(), 12);
    }
    put("\0\0", 2);
  }
  return out;
}

/// OBJ of the box using material `material` from `mtl` (written separately).
inline std::string ObjBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                          const std::string& mtl, const std::string& material) {
  std::ostringstream s;
  s << "mtllib " << mtl << "\nusemtl " << material << "\n";
  int n = 0;
  for (const auto& t : BoxTriangles(lo, hi)) {
    for (const auto& v : t) s << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << "\n";
    s << "f " << n + 1 << ' ' << n + 2 << ' ' << n + 3 << "\n";
    n += 3;
  }
  return s.str();
}

inline std::string Mtl(const std::string& material, const Eigen::Vector3d& rgb) {
  std::ostringstream s;
  s << "newmtl " << material << "\nKd " << rgb.x() << ' ' << rgb.y() << ' ' << rgb.z() << "\n";
  return s.str();
}

/// COLLADA of the box given in file units (`meter` metres each) with `up_axis` ("Z_UP",
/// "Y_UP"), its material of diffuse colour `rgb`.
inline std::string DaeBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double meter,
                          const std::string& up_axis, const Eigen::Vector3d& rgb) {
  const auto triangles = BoxTriangles(lo, hi);
  std::ostringstream pos, idx;
  int n = 0;
  for (const auto& t : triangles)
    for (const auto& v : t) {
      pos << v.x() << ' ' << v.y() << ' ' << v.z() << ' ';
      idx << n++ << ' ';
    }
  std::ostringstream s;
  s << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter=")"
    << meter << R"("/><up_axis>)" << up_axis << R"(</up_axis></asset>
  <library_effects><effect id="fx"><profile_COMMON><technique sid="common"><phong>
    <diffuse><color>)"
    << rgb.x() << ' ' << rgb.y() << ' ' << rgb.z() << R"( 1</color></diffuse>
  </phong></technique></profile_COMMON></effect></library_effects>
  <library_materials><material id="paint" name="paint"><instance_effect url="#fx"/></material></library_materials>
  <library_geometries><geometry id="box" name="box"><mesh>
    <source id="pos"><float_array id="pos-a" count=")"
    << 3 * n << R"(">)" << pos.str() << R"(</float_array>
      <technique_common><accessor source="#pos-a" count=")"
    << n
    << R"(" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#pos"/></vertices>
    <triangles count=")"
    << triangles.size() << R"(" material="m"><input semantic="VERTEX" source="#v" offset="0"/><p>)"
    << idx.str() << R"(</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="scene"><node id="n"><instance_geometry url="#box"><bind_material><technique_common><instance_material symbol="m" target="#paint"/></technique_common></bind_material></instance_geometry></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
  return s.str();
}

}  // namespace odori::robot::testing
