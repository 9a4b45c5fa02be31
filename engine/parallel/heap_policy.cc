#include "engine/parallel/heap_policy.h"

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace buckle::parallel {

void keep_freed_heap_for_reuse() {
#if defined(__GLIBC__)
  constexpr int kTopPadBytes = 16 << 20, kMmapThresholdBytes = 32 << 20;
  mallopt(M_MMAP_THRESHOLD, kMmapThresholdBytes);
  mallopt(M_TOP_PAD, kTopPadBytes);
#endif
}

}  // namespace buckle::parallel
