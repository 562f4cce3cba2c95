// ReadSymmetries (io/symmetry_io.h) on arbitrary bytes: identity first, then rigid transforms
// that WriteSymmetries writes back to the same list; or a runtime_error naming the file.
#include "ncslam/io/symmetry_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ncslam;
  const auto path = fuzz::WriteInput("symmetries.txt", data, size);
  std::vector<SE3> candidates;
  if (!fuzz::ReadsOrFailsNaming(path.string(), [&] { candidates = io::ReadSymmetries(path); })) {
    return 0;
  }
  if (candidates.empty() ||
      (candidates[0].Matrix() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff() != 0.0) {
    fuzz::Finding("ReadSymmetries did not return the identity first");
  }
  const auto copy = fuzz::ScratchDir::Path() / "symmetries_copy.txt";
  io::WriteSymmetries(copy, candidates);
  const std::vector<SE3> back = io::ReadSymmetries(copy);
  if (back.size() != candidates.size()) fuzz::Finding("symmetries read back differ in number");
  for (size_t i = 0; i < back.size(); ++i) {
    const double scale = 1.0 + candidates[i].translation().norm();
    if (!((back[i].Matrix() - candidates[i].Matrix()).cwiseAbs().maxCoeff() <= 1e-12 * scale)) {
      fuzz::Finding("a symmetry read back differs");
    }
  }
  return 0;
}
