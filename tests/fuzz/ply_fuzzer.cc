// ReadPly (io/ply_reader.h) on arbitrary bytes: a mesh that passes ValidateMesh (finite
// vertices and normals, triangle indices in range, colour and normal counts 0 or the vertex
// count), or a runtime_error naming the file.
#include <stdexcept>

#include "ncslam/io/ply_reader.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ncslam;
  const auto path = fuzz::WriteInput("mesh.ply", data, size);
  io::Mesh mesh;
  if (!fuzz::ReadsOrFailsNaming(path.string(), [&] { mesh = io::ReadPly(path); })) return 0;
  try {
    io::ValidateMesh(mesh, path.string());
  } catch (const std::invalid_argument& e) {
    fuzz::Finding(std::string("ReadPly returned an invalid mesh: ") + e.what());
  }
  return 0;
}
