#include "ncslam/pipeline/heap_tuning.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace ncslam {

bool KeepLargeBlocksInHeap(std::size_t max_heap_block) {
#if defined(__GLIBC__)
  const int block = static_cast<int>(max_heap_block);
  return mallopt(M_MMAP_THRESHOLD, block) == 1 && mallopt(M_TRIM_THRESHOLD, 2 * block) == 1;
#else
  (void)max_heap_block;
  return false;
#endif
}

bool ReleaseFreeHeapMemory() {
#if defined(__GLIBC__)
  return malloc_trim(0) == 1;
#else
  return false;
#endif
}

}  // namespace ncslam
