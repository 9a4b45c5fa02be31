add_library(buckle_test_support STATIC support/matrix_compare.cc support/paths.cc)
target_include_directories(buckle_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(buckle_test_support PUBLIC Eigen3::Eigen GTest::gtest buckle_warnings)

# One test executable per engine folder (tests/<folder> mirrors engine/<folder>), each linking
# its folder's library, in pipeline order.
buckle_test_folder(NAME numerics DEPS buckle_numerics)
buckle_test_folder(NAME io DEPS buckle_io)
buckle_test_folder(NAME model DEPS buckle_model)
buckle_test_folder(NAME control DEPS buckle_control)
buckle_test_folder(NAME simulate DEPS buckle_simulate)
buckle_test_folder(NAME study DEPS buckle_study)
buckle_test_folder(NAME sampling DEPS buckle_sampling buckle_io)  # io: /summary/morris of a plan's rows
buckle_test_folder(NAME evaluation DEPS buckle_evaluation)
# tests/parallel: the MPI wire format, the heap policy and (MPI builds) mpirun runs of buckle.
buckle_test_folder(NAME parallel DEPS buckle_parallel)
if(BUCKLE_WITH_MPI AND TARGET parallel_tests)
  target_compile_definitions(parallel_tests PRIVATE BUCKLE_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
buckle_test_folder(NAME runner DEPS buckle_runner)
buckle_test_folder(NAME optimize DEPS buckle_optimize)
# tests/cli: the buckle executable, run as a program.
buckle_test_folder(NAME cli DEPS buckle_control buckle_io buckle_sampling)
