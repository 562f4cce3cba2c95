#include "ncslam/pipeline/heap_tuning.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <memory>
#include <vector>

namespace ncslam {
namespace {

// Resident memory of this process, bytes (/proc/self/statm, second field, in pages).
double ResidentBytes() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

// (Not under AddressSanitizer, whose allocator replaces glibc's.)
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
// With large blocks kept in the heap (what `ncslam` does at start), memory freed below a block
// still in use stays resident; ReleaseFreeHeapMemory hands it back.
TEST(HeapTuning, ReleasesFreedHeapMemoryThatTheHeapKept) {
  ASSERT_TRUE(KeepLargeBlocksInHeap());
  constexpr size_t kBlock = size_t{1} << 20;
  std::vector<std::unique_ptr<char[]>> blocks;
  for (int i = 0; i < 96; ++i) {
    blocks.emplace_back(new char[kBlock]);
    std::memset(blocks.back().get(), 1, kBlock);  // resident
  }
  auto keep = std::make_unique<char[]>(kBlock);  // above them: the heap's top cannot shrink
  std::memset(keep.get(), 1, kBlock);
  blocks.clear();
  const double before = ResidentBytes();
  EXPECT_TRUE(ReleaseFreeHeapMemory());
  const double after = ResidentBytes();
  EXPECT_GT(before - after, 64.0 * kBlock)
      << "resident " << before / kBlock << " MB -> " << after / kBlock << " MB";
}
#endif

}  // namespace
}  // namespace ncslam
