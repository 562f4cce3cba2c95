#include "ncslam/io/ply_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ncslam/io/matrix_text.h"
#include "ncslam/io/ply_header.h"

namespace ncslam::io {
namespace {

template <typename T>
T Load(const char* bytes, bool swap) {
  char buffer[sizeof(T)];
  std::memcpy(buffer, bytes, sizeof(T));
  if (swap) std::reverse(buffer, buffer + sizeof(T));
  T value;
  std::memcpy(&value, buffer, sizeof(T));
  return value;
}

// Reads the values of the body one at a time, in either encoding.
class ValueReader {
 public:
  ValueReader(const std::string& data, size_t offset, PlyFormat format, std::string path)
      : data_(data), offset_(offset), format_(format), path_(std::move(path)) {
    const uint16_t one = 1;
    const bool host_little = *reinterpret_cast<const uint8_t*>(&one) == 1;
    swap_ = (format == PlyFormat::kBinaryLittleEndian) != host_little;
    if (format_ == PlyFormat::kAscii) text_.str(data_.substr(offset_));
  }

  size_t RemainingBytes() const { return data_.size() - offset_; }

  // Where the next value is, for error messages: element name and item index.
  void SetLocation(const std::string& element, size_t item) {
    element_ = &element;
    item_ = item;
  }
  void ClearLocation() { element_ = nullptr; }

  double Next(PlyType type) {
    if (format_ == PlyFormat::kAscii) {
      std::string token;
      if (!(text_ >> token)) Fail("unexpected end of file");
      char* end = nullptr;
      const double value = std::strtod(token.c_str(), &end);
      if (end != token.c_str() + token.size()) Fail("'" + token + "' is not a number");
      return value;
    }
    const int size = PlyTypeSize(type);
    if (offset_ + size > data_.size()) Fail("unexpected end of file (truncated data)");
    const char* p = data_.data() + offset_;
    offset_ += size;
    switch (type) {
      case PlyType::kInt8:
        return Load<int8_t>(p, swap_);
      case PlyType::kUint8:
        return Load<uint8_t>(p, swap_);
      case PlyType::kInt16:
        return Load<int16_t>(p, swap_);
      case PlyType::kUint16:
        return Load<uint16_t>(p, swap_);
      case PlyType::kInt32:
        return Load<int32_t>(p, swap_);
      case PlyType::kUint32:
        return Load<uint32_t>(p, swap_);
      case PlyType::kFloat32:
        return Load<float>(p, swap_);
      case PlyType::kFloat64:
        return Load<double>(p, swap_);
    }
    return 0.0;
  }

  [[noreturn]] void Fail(const std::string& what) const {
    if (element_ == nullptr) throw std::runtime_error(fmt::format("{}: {}", path_, what));
    throw std::runtime_error(fmt::format("{}: {} {}: {}", path_, *element_, item_, what));
  }

 private:
  const std::string& data_;
  size_t offset_;
  PlyFormat format_;
  std::string path_;
  bool swap_ = false;
  std::istringstream text_;
  const std::string* element_ = nullptr;
  size_t item_ = 0;
};

int FindProperty(const PlyElement& element, const std::string& name) {
  for (size_t i = 0; i < element.properties.size(); ++i) {
    if (element.properties[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

// Colour channels are bytes; float channels are in [0, 1].
uint8_t ColorByte(double value, PlyType type) {
  const bool is_float = type == PlyType::kFloat32 || type == PlyType::kFloat64;
  const double byte = is_float ? std::round(255.0 * value) : value;
  if (!(byte > 0.0)) return 0;  // also NaN
  return static_cast<uint8_t>(std::min(byte, 255.0));
}

// Reads one element's items into the mesh: vertex positions, normals and colours, face
// triangles (fan triangulated); the values of any other element or property are read and dropped.
void ReadElement(const PlyElement& element, ValueReader& reader, Mesh* mesh,
                 std::vector<Eigen::Vector3i>* triangles) {
  reader.ClearLocation();  // errors about the header name no item of an earlier element
  // Every item takes at least one byte, so a larger count means a corrupt header (and would
  // otherwise allocate without bound).
  if (element.count > reader.RemainingBytes()) {
    reader.Fail(fmt::format("element '{}': count {} exceeds the data in the file", element.name,
                            element.count));
  }
  int xyz[3] = {-1, -1, -1}, nxyz[3] = {-1, -1, -1}, rgb[3] = {-1, -1, -1};
  int indices = -1;
  if (element.name == "vertex") {
    const char* kAxes[] = {"x", "y", "z"};
    const char* kNormals[] = {"nx", "ny", "nz"};
    const char* kChannels[] = {"red", "green", "blue"};
    int num_normals = 0;
    std::string found_normals;
    for (int d = 0; d < 3; ++d) {
      xyz[d] = FindProperty(element, kAxes[d]);
      nxyz[d] = FindProperty(element, kNormals[d]);
      rgb[d] = FindProperty(element, kChannels[d]);
      if (xyz[d] < 0) reader.Fail(std::string("vertex element: no '") + kAxes[d] + "'");
      // A list is read and dropped: its vertex values would be left unset.
      const std::pair<int, const char*> read[] = {
          {xyz[d], kAxes[d]}, {nxyz[d], kNormals[d]}, {rgb[d], kChannels[d]}};
      for (const auto& [index, name] : read) {
        if (index >= 0 && element.properties[index].is_list) {
          reader.Fail(std::string("vertex element: '") + name + "' is a list");
        }
      }
      if (nxyz[d] >= 0) {
        found_normals += (num_normals++ > 0 ? ", '" : "'") + std::string(kNormals[d]) + "'";
      }
    }
    if (num_normals != 0 && num_normals != 3) {
      reader.Fail("vertex element: normals need all three of nx, ny, nz, found only " +
                  found_normals);
    }
    mesh->vertices.resize(static_cast<Eigen::Index>(element.count), 3);
    if (num_normals == 3) mesh->normals.resize(static_cast<Eigen::Index>(element.count), 3);
    if (rgb[0] >= 0 && rgb[1] >= 0 && rgb[2] >= 0) {
      mesh->colors.resize(static_cast<Eigen::Index>(element.count), 3);
    }
  } else if (element.name == "face") {
    indices = FindProperty(element, "vertex_indices");
    if (indices < 0) indices = FindProperty(element, "vertex_index");
    if (indices < 0 || !element.properties[indices].is_list) {
      reader.Fail("face element: no 'vertex_indices' list");
    }
  }
  std::vector<double> values;
  for (size_t item = 0; item < element.count; ++item) {
    reader.SetLocation(element.name, item);
    const auto row = static_cast<Eigen::Index>(item);
    for (size_t p = 0; p < element.properties.size(); ++p) {
      const PlyProperty& property = element.properties[p];
      const int index = static_cast<int>(p);
      if (!property.is_list) {
        const double value = reader.Next(property.type);
        for (int d = 0; d < 3; ++d) {
          if (index == xyz[d]) mesh->vertices(row, d) = value;
          if (index == nxyz[d] && mesh->HasNormals()) mesh->normals(row, d) = value;
          if (index == rgb[d] && mesh->HasColors()) {
            mesh->colors(row, d) = ColorByte(value, property.type);
          }
        }
        continue;
      }
      // An ascii count can be anything strtod reads: NaN, or 2.5.
      const double count = reader.Next(property.count_type);
      if (!(count >= 0 && count <= reader.RemainingBytes()) || count != std::floor(count)) {
        reader.Fail(fmt::format("bad list length {}", count));
      }
      values.resize(static_cast<size_t>(count));
      for (double& v : values) v = reader.Next(property.type);
      if (index != indices) continue;
      if (values.size() < 3) reader.Fail("a face with fewer than 3 vertices");
      for (double v : values) {
        if (!(v >= 0.0 && v <= std::numeric_limits<int>::max()) || v != std::floor(v)) {
          reader.Fail(fmt::format("vertex index {} out of range", v));
        }
      }
      for (size_t k = 1; k + 1 < values.size(); ++k) {  // fan triangulation
        triangles->emplace_back(static_cast<int>(values[0]), static_cast<int>(values[k]),
                                static_cast<int>(values[k + 1]));
      }
    }
  }
}

}  // namespace

Mesh ReadPly(const std::filesystem::path& path) {
  const std::string name = path.string();
  const std::string data = ReadTextFile(path);
  const PlyHeader header = ParsePlyHeader(data, name);
  const auto num_vertex_elements =
      std::count_if(header.elements.begin(), header.elements.end(),
                    [](const PlyElement& e) { return e.name == "vertex"; });
  if (num_vertex_elements != 1) {
    throw std::runtime_error(fmt::format(
        "{}: bad PLY header: expected one vertex element, found {}", name, num_vertex_elements));
  }
  ValueReader reader(data, header.body_offset, header.format, name);
  Mesh mesh;
  std::vector<Eigen::Vector3i> triangles;
  for (const PlyElement& element : header.elements) ReadElement(element, reader, &mesh, &triangles);
  mesh.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t i = 0; i < triangles.size(); ++i) mesh.triangles.row(i) = triangles[i];
  try {
    ValidateMesh(mesh, name);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  return mesh;
}

}  // namespace ncslam::io
