// ReadSequenceMeta (io/sequence_meta.h) on arbitrary bytes: depth_scale and fps within their
// ranges, or a runtime_error naming the file.
#include "ncslam/io/sequence_meta.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ncslam;
  const auto path = fuzz::WriteInput("meta.yaml", data, size);
  io::SequenceMeta meta;
  if (!fuzz::ReadsOrFailsNaming(path.string(), [&] { meta = io::ReadSequenceMeta(path); })) {
    return 0;
  }
  if (!(meta.depth_scale >= io::kMinDepthScale && meta.depth_scale <= io::kMaxDepthScale &&
        meta.fps >= io::kMinFps && meta.fps <= io::kMaxFps)) {
    fuzz::Finding("ReadSequenceMeta returned a depth_scale or fps out of its range");
  }
  return 0;
}
