// The header of a PLY file (ascii or binary): its format and its elements with their
// properties, in file order. Used by ReadPly.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace ncslam::io {

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };
enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;  // of the value, or of the list items
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;  // of the list length
};

struct PlyElement {
  std::string name;
  size_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  size_t body_offset = 0;  // first byte after the end_header line
};

// Bytes of one binary value.
int PlyTypeSize(PlyType type);

// Parses the header at the start of `data`. Throws std::runtime_error starting with `name`
// when it does not start with "ply", has no format or end_header line, or has a line it does
// not understand.
PlyHeader ParsePlyHeader(const std::string& data, const std::string& name);

}  // namespace ncslam::io
