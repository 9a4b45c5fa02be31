#pragma once
// How the process's heap treats freed memory (glibc malloc), set once at start-up by the CLI
// and the benchmarks.
//
// The engine's working set is made of many dense matrices of 0.1-0.3 MB (a truth plane's
// 143 x 143 matrix exponential temporaries, the lifted maps of plant_family.h) that are freed
// and allocated again at every node of a plant family and every sample of a sweep. With
// glibc's defaults the heap top is given back to the kernel as soon as ~0.5 MB are free there,
// so the next allocations fault every page in again and the kernel zeroes them: measured, a
// paper truth plant build (`BM_TruthPlantBuild/0`) spent ~30 % of its time in page faults and
// page clearing. The policy: blocks below 32 MB come from the heap, not from a mapping of
// their own (M_MMAP_THRESHOLD; glibc's default of 128 KB, raised only as mapped blocks are
// freed, maps each such matrix while the heap top is short), and 16 MB of freed heap top are
// kept for reuse (M_TOP_PAD; it applies to the main heap and to the worker threads' arenas).
// The cost: up to 16 MB of freed memory per arena stays mapped; freed space beyond that is
// still returned, and the resident set stays bounded by the peak working set.
// Only the allocation policy changes: every computed number is the same.

namespace buckle::parallel {

// Applies the policy above (a no-op where the C library is not glibc). Call before the work.
void keep_freed_heap_for_reuse();

}  // namespace buckle::parallel
