// The only file that sees Assimp: mesh files in, odori's TriangleMesh out.
#include "sim/robot/mesh_file.h"

#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <cstring>
#include <exception>
#include <string>

#include "common/file_io.h"

namespace odori::robot {
namespace {

// Whether the file is of a format, by the importer that read it (else by its extension).
bool ReadAs(const aiScene& scene, const std::filesystem::path& path, const char* importer,
            const char* extension) {
  aiString format;
  if (scene.mMetaData && scene.mMetaData->Get("SourceAsset_Format", format))
    return std::strstr(format.C_Str(), importer) != nullptr;
  return LowercaseExtension(path) == extension;
}

// Assimp brings every COLLADA file to y up (after its <unit> scale); URDF meshes are z up.
Eigen::Vector3f ZUp(const aiVector3D& v, bool from_y_up) {
  return from_y_up ? Eigen::Vector3f(v.x, -v.z, v.y) : Eigen::Vector3f(v.x, v.y, v.z);
}

std::optional<Eigen::Vector3f> DiffuseOf(const aiMaterial* material) {
  if (!material) return std::nullopt;
  // Importers that have no materials (STL) give every mesh a white default one.
  aiString name;
  if (material->Get(AI_MATKEY_NAME, name) == AI_SUCCESS &&
      std::strcmp(name.C_Str(), AI_DEFAULT_MATERIAL_NAME) == 0)
    return std::nullopt;
  aiColor4D c;
  if (material->Get(AI_MATKEY_COLOR_DIFFUSE, c) != AI_SUCCESS) return std::nullopt;
  const Eigen::Vector3f rgb = Eigen::Vector3f(c.r, c.g, c.b).cwiseMax(0.0f).cwiseMin(1.0f);
  if (!rgb.allFinite()) return std::nullopt;
  return rgb;
}

Result<TriangleMesh> Convert(const aiScene& scene, const std::filesystem::path& path) {
  const std::string where = path.string();
  const bool y_up = ReadAs(scene, path, "Collada", "dae");
  std::size_t vertices = 0, triangles = 0;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* in = scene.mMeshes[m];
    if (!(in->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    vertices += in->mNumVertices;
    triangles += in->mNumFaces;
  }
  if (triangles == 0) return Fail(where, "mesh file holds no triangles");
  if (vertices > kMaxMeshVertices || triangles > kMaxMeshTriangles)
    return Fail(where, "mesh has " + std::to_string(vertices) + " vertices and " +
                           std::to_string(triangles) + " triangles, over the " +
                           std::to_string(kMaxMeshVertices) + " of each odori reads");

  TriangleMesh out;
  out.source = where;
  out.vertices.reserve(vertices * 6);
  out.indices.reserve(triangles * 3);
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* in = scene.mMeshes[m];
    if (!(in->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || in->mNumFaces == 0) continue;
    const auto base = static_cast<std::uint32_t>(out.vertex_count());
    for (unsigned v = 0; v < in->mNumVertices; ++v) {
      const Eigen::Vector3f p = ZUp(in->mVertices[v], y_up);
      Eigen::Vector3f n = in->mNormals ? ZUp(in->mNormals[v], y_up) : Eigen::Vector3f::Zero();
      n = n.allFinite() && n.norm() > 1e-6f ? n.normalized() : Eigen::Vector3f::Zero();
      out.vertices.insert(out.vertices.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
    }
    TriangleMesh::Part part;
    part.first_index = static_cast<std::uint32_t>(out.indices.size());
    for (unsigned f = 0; f < in->mNumFaces; ++f) {
      const aiFace& face = in->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (unsigned k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= in->mNumVertices)
          return Fail(where, "a triangle refers to a vertex the mesh does not have");
        out.indices.push_back(base + face.mIndices[k]);
      }
    }
    part.index_count = static_cast<std::uint32_t>(out.indices.size()) - part.first_index;
    if (part.index_count == 0) continue;
    part.diffuse = in->mMaterialIndex < scene.mNumMaterials
                       ? DiffuseOf(scene.mMaterials[in->mMaterialIndex])
                       : std::nullopt;
    out.parts.push_back(part);
  }
  // A vertex still without a normal takes that of a triangle it belongs to.
  for (std::size_t t = 0; t < out.indices.size(); t += 3) {
    const std::uint32_t* tri = &out.indices[t];
    const Eigen::Vector3f a = out.position(tri[0]), b = out.position(tri[1]),
                          c = out.position(tri[2]);
    Eigen::Vector3f n = (b - a).cross(c - a);
    n = n.norm() > 0.0f ? n.normalized() : Eigen::Vector3f::UnitZ();
    for (int k = 0; k < 3; ++k) {
      float* normal = out.vertices.data() + 6 * tri[k] + 3;
      if (Eigen::Vector3f::Map(normal).squaredNorm() == 0.0f) Eigen::Vector3f::Map(normal) = n;
    }
  }
  for (float v : out.vertices)
    if (!std::isfinite(v)) return Fail(where, "mesh has a coordinate that is not a finite number");
  FinishMesh(&out);
  return out;
}

}  // namespace

Result<TriangleMesh> ReadMeshFile(const std::filesystem::path& path) {
  const std::string where = path.string();
  try {
    Assimp::Importer importer;
    importer.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, 60.0f);
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                                aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const aiScene* scene = importer.ReadFile(
        where, aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_SortByPType);
    if (!scene) return Fail(where, std::string("cannot read mesh: ") + importer.GetErrorString());
    // STL's facet normals are often zeros: shade it from its geometry instead. Smoothing keeps
    // edges sharper than 60 degrees; identical vertices are then shared.
    const bool stl = ReadAs(*scene, path, "STL", "stl");
    const unsigned steps = aiProcess_GenSmoothNormals | aiProcess_JoinIdenticalVertices;
    scene = importer.ApplyPostProcessing(stl ? steps | aiProcess_DropNormals : steps);
    if (!scene) return Fail(where, std::string("cannot read mesh: ") + importer.GetErrorString());
    return Convert(*scene, path);
  } catch (const std::exception& e) {
    // Assimp reports through return values; what escapes is memory running out.
    return Fail(where, std::string("cannot read mesh: ") + e.what());
  }
}

}  // namespace odori::robot
