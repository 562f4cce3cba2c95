// Per-frame buffers without page faults. glibc serves every allocation above its mmap
// threshold (128 kB at start, then the size of the largest block freed so far, but a block of
// exactly that size is mmapped again) with a fresh mmap, and returns it to the kernel on free;
// each new page then costs a page fault when first written. A 640x480 frame's images (depth,
// points, normals, temporaries: ~13 MB) are such blocks, and on the 2-core VM their page
// faults took 25 of the 30 ms of Preprocess; with the heap kept, Preprocess takes 5 ms.
//
// Call once at program start (apps, benchmarks), not from library code: it sets process-wide
// allocator options. Blocks up to `max_heap_block` bytes (glibc allows at most 32 MB) then
// come from the heap and stay there for reuse (the heap keeps up to 2 * max_heap_block of free
// memory instead of trimming it).
#pragma once

#include <cstddef>

namespace ncslam {

// Returns false where the C library is not glibc (nothing is done) or rejects the size.
bool KeepLargeBlocksInHeap(std::size_t max_heap_block = std::size_t{32} << 20);

// Returns the free memory of every allocator arena to the system (glibc: malloc_trim(0)), the
// counterpart of KeepLargeBlocksInHeap for the rare points where a large transient allocation
// has just gone (a reconstruction round): the next frame's buffers then fault in again once.
// Returns false where the C library is not glibc or nothing could be released.
bool ReleaseFreeHeapMemory();

}  // namespace ncslam
