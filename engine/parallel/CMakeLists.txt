# engine/parallel: everything MPI (the MPI job, mpi_session; message encoding, the wire format of sample
# outcomes, the sample pool of `buckle run` and the design group of `buckle optimize`) and the
# heap policy. Between evaluation (whose outcomes it ships) and the runner and optimizer (which
# drive it). Without -DBUCKLE_WITH_MPI=ON it builds one-process fallbacks, so callers need no
# #ifdef for the mpi_session functions.
buckle_library(NAME parallel DEPS buckle_evaluation OpenMP::OpenMP_CXX)
if(BUCKLE_WITH_MPI)
  target_link_libraries(buckle_parallel PUBLIC MPI::MPI_CXX)
  # Seen by every target that links buckle_parallel (runner, optimize, cli, their tests): the
  # MPI code paths.
  target_compile_definitions(buckle_parallel PUBLIC BUCKLE_WITH_MPI=1)
endif()
