# engine/parallel: process-level parallelism (MPI session, byte encoding of messages). Used by
# study (the distributed batch runner and optimizer) and cli (MPI_Init/Finalize in main), like
# io; depends on nothing of buckle. Without -DBUCKLE_WITH_MPI=ON it builds the one-process
# stubs, so callers need no #ifdef for the session functions.
buckle_library(NAME parallel)
if(BUCKLE_WITH_MPI)
  target_link_libraries(buckle_parallel PUBLIC MPI::MPI_CXX)
  # Seen by every target that links buckle_parallel (study, cli, tests): the MPI code paths.
  target_compile_definitions(buckle_parallel PUBLIC BUCKLE_WITH_MPI=1)
endif()
