// ReadCameraIntrinsics (io/camera_io.h) on arbitrary bytes: an upper-triangular K with last row
// [0 0 1] and focal lengths in [1, 1e6], which WriteCameraIntrinsics writes back exactly; or a
// runtime_error naming the file.
#include "ncslam/io/camera_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ncslam;
  const auto path = fuzz::WriteInput("cam_K.txt", data, size);
  Eigen::Matrix3d K;
  if (!fuzz::ReadsOrFailsNaming(path.string(), [&] { K = io::ReadCameraIntrinsics(path); })) {
    return 0;
  }
  if (!K.allFinite() || K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0 ||
      !(K(0, 0) >= 1.0 && K(0, 0) <= 1e6) || !(K(1, 1) >= 1.0 && K(1, 1) <= 1e6)) {
    fuzz::Finding("ReadCameraIntrinsics returned a K it documents as an error");
  }
  const auto copy = fuzz::ScratchDir::Path() / "cam_K_copy.txt";
  io::WriteCameraIntrinsics(copy, K);
  if (io::ReadCameraIntrinsics(copy) != K) fuzz::Finding("K read back differs");
  return 0;
}
