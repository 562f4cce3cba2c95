// ReadRunFrameStates (io/run_states.h) on arbitrary bytes as run.yaml: the per-frame states, or
// a runtime_error naming the file.
#include "ncslam/io/run_states.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ncslam;
  const auto path = fuzz::WriteInput("run.yaml", data, size);
  fuzz::ReadsOrFailsNaming(path.string(), [&] { io::ReadRunFrameStates(path); });
  return 0;
}
