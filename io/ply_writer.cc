#include "ncslam/io/ply_writer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "ncslam/io/matrix_text.h"

namespace ncslam::io {
namespace {

// Appends the little-endian bytes of a value.
template <typename T>
void AppendLittleEndian(T value, std::string* out) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  const uint16_t one = 1;
  if (*reinterpret_cast<const uint8_t*>(&one) != 1) std::reverse(bytes, bytes + sizeof(T));
  out->append(bytes, sizeof(T));
}

}  // namespace

void WritePly(const std::filesystem::path& path, const Mesh& mesh, PlyEncoding encoding) {
  try {
    ValidateMesh(mesh, path.string());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("cannot write: ") + e.what());
  }
  const bool binary = encoding == PlyEncoding::kBinary;
  std::string out = "ply\n";
  out += binary ? "format binary_little_endian 1.0\n" : "format ascii 1.0\n";
  out += "comment written by ncslam\n";
  out += fmt::format("element vertex {}\n", mesh.NumVertices());
  out += "property float x\nproperty float y\nproperty float z\n";
  if (mesh.HasNormals()) out += "property float nx\nproperty float ny\nproperty float nz\n";
  if (mesh.HasColors()) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (!mesh.IsPointCloud()) {
    out += fmt::format("element face {}\n", mesh.NumTriangles());
    out += "property list uchar int vertex_indices\n";
  }
  out += "end_header\n";

  for (int i = 0; i < mesh.NumVertices(); ++i) {
    const float x = static_cast<float>(mesh.vertices(i, 0));
    const float y = static_cast<float>(mesh.vertices(i, 1));
    const float z = static_cast<float>(mesh.vertices(i, 2));
    float n[3] = {0.0f, 0.0f, 0.0f};
    for (int d = 0; d < 3 && mesh.HasNormals(); ++d) n[d] = static_cast<float>(mesh.normals(i, d));
    if (binary) {
      AppendLittleEndian(x, &out);
      AppendLittleEndian(y, &out);
      AppendLittleEndian(z, &out);
      for (int d = 0; d < 3 && mesh.HasNormals(); ++d) AppendLittleEndian(n[d], &out);
      for (int c = 0; c < 3 && mesh.HasColors(); ++c) {
        out.push_back(static_cast<char>(mesh.colors(i, c)));
      }
    } else {
      out += fmt::format("{} {} {}", x, y, z);
      if (mesh.HasNormals()) out += fmt::format(" {} {} {}", n[0], n[1], n[2]);
      if (mesh.HasColors()) {
        out += fmt::format(" {} {} {}", mesh.colors(i, 0), mesh.colors(i, 1), mesh.colors(i, 2));
      }
      out += '\n';
    }
  }
  for (int i = 0; i < mesh.NumTriangles(); ++i) {
    if (binary) {
      out.push_back(static_cast<char>(3));
      for (int k = 0; k < 3; ++k) AppendLittleEndian<int32_t>(mesh.triangles(i, k), &out);
    } else {
      out += fmt::format("3 {} {} {}\n", mesh.triangles(i, 0), mesh.triangles(i, 1),
                         mesh.triangles(i, 2));
    }
  }
  WriteTextFile(path, out);
}

}  // namespace ncslam::io
