// ReadRunTrf (io/run_trf.h) on arbitrary bytes as run.yaml: the TRF estimate (a rigid fused
// frame, unit rotations), nothing, or a runtime_error naming the file.
#include "ncslam/io/run_trf.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ncslam;
  const auto path = fuzz::WriteInput("run.yaml", data, size);
  std::optional<io::RunTrf> trf;
  if (!fuzz::ReadsOrFailsNaming(path.string(), [&] { trf = io::ReadRunTrf(path); }) || !trf) {
    return 0;
  }
  if (!trf->T_srf_trf.translation().allFinite() ||
      std::abs(trf->T_srf_trf.rotation().norm() - 1.0) > 1e-9) {
    fuzz::Finding("ReadRunTrf returned a fused frame that is not finite and rigid");
  }
  for (const io::RunTrfPrediction& p : trf->predictions) {
    if (std::abs(p.q_srf_trf.norm() - 1.0) > 1e-9 || !std::isfinite(p.weight)) {
      fuzz::Finding(
          "ReadRunTrf returned a prediction that is not a unit rotation or finite weight");
    }
  }
  return 0;
}
