// Tests of engine/parallel/heap_policy: freed heap memory stays mapped for reuse.
//
// Oracle: glibc's own account of the heap (mallinfo2: keepcost = the free space at the heap
// top that could be returned to the kernel). Each CTest case runs in a fresh process, so the
// policy is applied here before the heap has grown.

#include "engine/parallel/heap_policy.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace buckle::parallel {
namespace {

TEST(HeapPolicy, FreedMatrixSizedBlocksStayInTheHeapForTheNextAllocations) {
#if !defined(__GLIBC__)
  GTEST_SKIP() << "the policy is a glibc malloc setting";
#else
  keep_freed_heap_for_reuse();
  // 32 blocks of 200 KB (a truth plane's 143 x 143 matrix is 164 KB), written to, then freed.
  // With glibc's defaults each is above the mmap threshold (128 KB) and comes from its own
  // mapping, unmapped again on free: keepcost stays below 1 MB and every new block faults its
  // pages in again (checked: this test fails without the call above).
  constexpr std::size_t kBlock = 200 * 1024, kCount = 32;
  std::vector<void*> blocks;
  for (std::size_t i = 0; i < kCount; ++i) {
    blocks.push_back(std::malloc(kBlock));
    ASSERT_NE(blocks.back(), nullptr);
    std::memset(blocks.back(), 1, kBlock);
  }
  for (auto it = blocks.rbegin(); it != blocks.rend(); ++it) std::free(*it);
  const struct mallinfo2 after = mallinfo2();
  EXPECT_GE(after.keepcost, kBlock * kCount) << "freed blocks were returned to the kernel";
#endif
}

}  // namespace
}  // namespace buckle::parallel
