#include "ncslam/io/ply_header.h"

#include <fmt/format.h>

#include <sstream>
#include <stdexcept>
#include <utility>

namespace ncslam::io {
namespace {

bool ParseType(const std::string& name, PlyType* type) {
  static const std::pair<const char*, PlyType> kNames[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& [n, t] : kNames) {
    if (name == n) {
      *type = t;
      return true;
    }
  }
  return false;
}

}  // namespace

int PlyTypeSize(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

PlyHeader ParsePlyHeader(const std::string& data, const std::string& path) {
  PlyHeader header;
  std::vector<PlyElement>* elements = &header.elements;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(fmt::format("{}: bad PLY header: {}", path, what));
  };
  if (data.compare(0, 3, "ply") != 0) fail("the file does not start with 'ply'");
  size_t offset = 0;
  bool have_format = false;
  for (int line_number = 1;; ++line_number) {
    const size_t end = data.find('\n', offset);
    if (end == std::string::npos) fail("no end_header line");
    std::string line = data.substr(offset, end - offset);
    offset = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream tokens(line);
    std::string keyword;
    tokens >> keyword;
    if (line_number == 1) {
      if (keyword != "ply") fail("the file does not start with 'ply'");
      continue;
    }
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") break;
    if (keyword == "format") {
      std::string name;
      tokens >> name;
      if (name == "ascii") {
        header.format = PlyFormat::kAscii;
      } else if (name == "binary_little_endian") {
        header.format = PlyFormat::kBinaryLittleEndian;
      } else if (name == "binary_big_endian") {
        header.format = PlyFormat::kBinaryBigEndian;
      } else {
        fail("unknown format '" + name + "'");
      }
      have_format = true;
    } else if (keyword == "element") {
      PlyElement element;
      long long count = -1;
      if (!(tokens >> element.name >> count) || count < 0) fail("bad element line: " + line);
      element.count = static_cast<size_t>(count);
      elements->push_back(element);
    } else if (keyword == "property") {
      if (elements->empty()) fail("property before any element");
      PlyProperty property;
      std::string type_name;
      tokens >> type_name;
      if (type_name == "list") {
        std::string count_name, item_name;
        tokens >> count_name >> item_name >> property.name;
        property.is_list = true;
        if (!ParseType(count_name, &property.count_type) || !ParseType(item_name, &property.type))
          fail("bad list property: " + line);
      } else {
        tokens >> property.name;
        if (!ParseType(type_name, &property.type)) fail("unknown property type in: " + line);
      }
      if (property.name.empty()) fail("property without a name: " + line);
      elements->back().properties.push_back(property);
    } else {
      fail("unknown header line: " + line);
    }
  }
  if (!have_format) fail("no format line");
  header.body_offset = offset;
  return header;
}

}  // namespace ncslam::io
