# BLAS and LAPACK for buckle: one target, buckle_blas, that every LAPACK caller links.
#
# BUCKLE_BLAS=openblas (default): Debian's libopenblas-pthread-dev, OpenBLAS run on one thread.
#   Eigen's large dense products (matrix exponentials of the truth plant, the lifted input
#   matrices, GEMM in the stability scan) are routed to it with EIGEN_USE_BLAS, and our own
#   LAPACK calls (dgees, dgeev, dgebal, ...) use OpenBLAS's LAPACK. One thread per call, because
#   buckle parallelises over samples (OpenMP/MPI): a threaded BLAS inside each sample would
#   oversubscribe the cores (cmake/openblas_one_thread.cc). The pthreads build, because it keeps
#   that setting. Debian's OpenMP build did not: `mpirun -n 2 --bind-to none buckle run
#   --threads 1` gave samples whose last bits differed from the single-process run, and the same
#   with OMP_NUM_THREADS=1 did not (OpenBLAS's OpenMP build follows OpenMP's thread count
#   outside an active parallel region). Debian's serial build (libopenblas-serial-dev) is not
#   safe to call from two threads at once (built without USE_LOCKING: two-thread sweeps gave
#   wrong samples). OpenBLAS picks its kernels for the CPU at run time, so the last bits of a
#   result can differ between CPU types (not between runs on one machine).
# BUCKLE_BLAS=reference: Debian's reference BLAS/LAPACK (liblapack-dev), Eigen's own GEMM;
#   about 2x slower on the truth-plant build, bit-identical on every x86-64 host.
#
# Both are linked by full path from their Debian folders (not through the libblas.so.3 /
# liblapack.so.3 alternatives), and the build RPATH pins that folder, so which BLAS a binary
# uses does not depend on how the machine's alternatives are set. CHOLMOD asks for
# libblas.so.3 / liblapack.so.3 itself and finds them through the alternatives; that is harmless
# as long as the executable has loaded its own BLAS first, under the same name (reference) or
# ahead of CHOLMOD's in symbol lookup (OpenBLAS provides every BLAS and LAPACK symbol).
set(BUCKLE_BLAS "openblas" CACHE STRING "BLAS/LAPACK implementation: openblas or reference")
set_property(CACHE BUCKLE_BLAS PROPERTY STRINGS openblas reference)

set(_buckle_libdir /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE})
add_library(buckle_blas INTERFACE)
if(BUCKLE_BLAS STREQUAL "openblas")
  find_library(BUCKLE_OPENBLAS_LIBRARY NAMES openblas
    PATHS ${_buckle_libdir}/openblas-pthread NO_DEFAULT_PATH)
  if(NOT BUCKLE_OPENBLAS_LIBRARY)
    message(FATAL_ERROR "BUCKLE_BLAS=openblas: ${_buckle_libdir}/openblas-pthread/libopenblas.so "
      "not found. Install Debian's libopenblas-pthread-dev (scripts/setup.sh does), or configure "
      "with -DBUCKLE_BLAS=reference.")
  endif()
  target_link_libraries(buckle_blas INTERFACE ${BUCKLE_OPENBLAS_LIBRARY})
  target_sources(buckle_blas INTERFACE ${CMAKE_CURRENT_LIST_DIR}/openblas_one_thread.cc)
  # Must be global: every translation unit that instantiates an Eigen product has to agree.
  add_compile_definitions(EIGEN_USE_BLAS)
elseif(BUCKLE_BLAS STREQUAL "reference")
  find_library(BUCKLE_REFLAPACK_LIBRARY NAMES lapack PATHS ${_buckle_libdir}/lapack NO_DEFAULT_PATH)
  find_library(BUCKLE_REFBLAS_LIBRARY NAMES blas PATHS ${_buckle_libdir}/blas NO_DEFAULT_PATH)
  if(NOT BUCKLE_REFLAPACK_LIBRARY OR NOT BUCKLE_REFBLAS_LIBRARY)
    message(FATAL_ERROR "BUCKLE_BLAS=reference: ${_buckle_libdir}/lapack/liblapack.so or "
      "${_buckle_libdir}/blas/libblas.so not found. Install Debian's liblapack-dev and libblas-dev.")
  endif()
  # --no-as-needed: buckle calls no BLAS routine itself, so the linker would drop libblas.so.3,
  # and the copy CHOLMOD then loads (its own RUNPATH, $ORIGIN, overrides ours) would come
  # through the alternatives. Loaded by the executable, it is the one every library gets.
  target_link_libraries(buckle_blas INTERFACE ${BUCKLE_REFLAPACK_LIBRARY}
    -Wl,--push-state,--no-as-needed ${BUCKLE_REFBLAS_LIBRARY} -Wl,--pop-state)
else()
  message(FATAL_ERROR "BUCKLE_BLAS must be 'openblas' or 'reference', not '${BUCKLE_BLAS}'")
endif()
message(STATUS "buckle: BLAS/LAPACK = ${BUCKLE_BLAS}")
