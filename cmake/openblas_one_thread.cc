// Compiled into every executable that links buckle_blas with BUCKLE_BLAS=openblas
// (cmake/Blas.cmake, INTERFACE_SOURCES): before main() runs, OpenBLAS is told to use one
// thread. buckle parallelises over samples with OpenMP; a BLAS call made inside a parallel
// region runs single-threaded anyway (Debian's OpenMP build of OpenBLAS checks
// omp_in_parallel), and this makes calls outside one (a single `buckle simulate`, the
// nominal design of a sweep) single-threaded too, so that a result never depends on how
// many threads OpenBLAS would otherwise have split a product over, and never oversubscribes
// the cores. Shared libraries are initialised before the executable's static objects, so
// OpenBLAS is ready when this runs. No external symbols: the copies that land in static
// libraries are never pulled in, and executables get exactly one.
extern "C" void openblas_set_num_threads(int num_threads);

namespace {
[[maybe_unused]] const bool kOpenblasOneThread = [] {
  openblas_set_num_threads(1);
  return true;
}();
}  // namespace
