#include "ncslam/io/mesh_io.h"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace ncslam::io {
namespace {

uint8_t ToByte(float channel) {
  const float byte = std::round(255.0f * channel);
  if (!(byte > 0.0f)) return 0;
  return static_cast<uint8_t>(std::min(byte, 255.0f));
}

// The diffuse colour of a sub-mesh's material, mid-grey when it has none.
aiColor4D MaterialColor(const aiScene& scene, const aiMesh& mesh) {
  aiColor4D color(0.5f, 0.5f, 0.5f, 1.0f);
  if (mesh.mMaterialIndex < scene.mNumMaterials) {
    scene.mMaterials[mesh.mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE, color);
  }
  return color;
}

bool ReferencesMeshes(const aiNode* node) {
  if (node == nullptr) return false;
  if (node->mNumMeshes > 0) return true;
  for (unsigned i = 0; i < node->mNumChildren; ++i) {
    if (ReferencesMeshes(node->mChildren[i])) return true;
  }
  return false;
}

Mesh MergeMeshes(const aiScene& scene) {
  size_t num_vertices = 0;
  bool any_colors = false;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    num_vertices += scene.mMeshes[m]->mNumVertices;
    any_colors = any_colors || scene.mMeshes[m]->HasVertexColors(0);
  }
  Mesh merged;
  merged.vertices.resize(static_cast<Eigen::Index>(num_vertices), 3);
  if (any_colors) merged.colors.resize(static_cast<Eigen::Index>(num_vertices), 3);
  std::vector<Eigen::Vector3i> triangles;
  Eigen::Index base = 0;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    const aiColor4D material_color = MaterialColor(scene, mesh);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      merged.vertices.row(base + v) << p.x, p.y, p.z;
      if (any_colors) {
        const aiColor4D c = mesh.HasVertexColors(0) ? mesh.mColors[0][v] : material_color;
        merged.colors.row(base + v) << ToByte(c.r), ToByte(c.g), ToByte(c.b);
      }
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      triangles.emplace_back(static_cast<int>(base + face.mIndices[0]),
                             static_cast<int>(base + face.mIndices[1]),
                             static_cast<int>(base + face.mIndices[2]));
    }
    base += mesh.mNumVertices;
  }
  merged.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t i = 0; i < triangles.size(); ++i) merged.triangles.row(i) = triangles[i];
  return merged;
}

Mesh ReadWithAssimp(const std::filesystem::path& path) {
  Assimp::Importer importer;
  // Without aiProcess_PreTransformVertices first: it rejects scenes whose meshes hang off no
  // node (some point-cloud importers); it is applied next when nodes do reference the meshes.
  const aiScene* scene =
      importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                           aiProcess_ValidateDataStructure);
  if (scene != nullptr && ReferencesMeshes(scene->mRootNode)) {
    scene = importer.ApplyPostProcessing(aiProcess_PreTransformVertices);
  }
  if (scene == nullptr) {
    throw std::runtime_error(
        fmt::format("{}: cannot read mesh: {}", path.string(), importer.GetErrorString()));
  }
  return MergeMeshes(*scene);
}

}  // namespace

Mesh ReadMesh(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error(fmt::format("{}: mesh file not found", path.string()));
  }
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  Mesh mesh = extension == ".ply" ? ReadPly(path) : ReadWithAssimp(path);
  if (mesh.NumVertices() == 0) {
    throw std::runtime_error(fmt::format("{}: the file holds no vertices", path.string()));
  }
  try {
    ValidateMesh(mesh, path.string());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  return mesh;
}

}  // namespace ncslam::io
