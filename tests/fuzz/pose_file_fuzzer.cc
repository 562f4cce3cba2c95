// ReadPoseFile (io/pose_io.h) on arbitrary bytes: a rigid transform with a translation within
// kMaxPoseTranslation, which WritePoseFile writes back to the same pose; or a runtime_error
// naming the file.
#include <cmath>

#include "ncslam/io/pose_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ncslam;
  const auto path = fuzz::WriteInput("000000.txt", data, size);
  SE3 T;
  if (!fuzz::ReadsOrFailsNaming(path.string(), [&] { T = io::ReadPoseFile(path); })) return 0;
  if (!T.Matrix().allFinite() || !(T.translation().norm() <= io::kMaxPoseTranslation)) {
    fuzz::Finding("ReadPoseFile returned a pose that is not finite or too far");
  }
  const auto copy = fuzz::ScratchDir::Path() / "000001.txt";
  io::WritePoseFile(copy, T);
  const SE3 back = io::ReadPoseFile(copy);
  if (!((back.Matrix() - T.Matrix()).cwiseAbs().maxCoeff() <=
        1e-12 * (1.0 + T.translation().norm()))) {
    fuzz::Finding("a pose read back after WritePoseFile differs");
  }
  return 0;
}
