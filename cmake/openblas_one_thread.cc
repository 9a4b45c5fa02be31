// Compiled into every executable that links buckle_blas with BUCKLE_BLAS=openblas
// (cmake/Blas.cmake, INTERFACE_SOURCES): before main() runs, OpenBLAS is told to use one
// thread for every call. buckle parallelises over samples (OpenMP threads, MPI ranks); a
// threaded BLAS inside each sample would oversubscribe the cores, and whether a call was split
// over threads would change the last bits of its result (a result must not depend on how the
// samples were spread). Debian's pthreads build of OpenBLAS keeps this setting for good and is
// safe to call from several threads at once (cmake/Blas.cmake says why not the OpenMP or the
// serial build). Shared libraries are initialised before the executable's static objects, so
// OpenBLAS is ready when this runs. No external symbols: the copies that land in static
// libraries are never pulled in, and executables get exactly one.
extern "C" void openblas_set_num_threads(int num_threads);

namespace {
[[maybe_unused]] const bool kOpenblasOneThread = [] {
  openblas_set_num_threads(1);
  return true;
}();
}  // namespace
