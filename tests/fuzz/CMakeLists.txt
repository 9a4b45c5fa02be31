# libFuzzer target for the study-file parser (-DBUCKLE_BUILD_FUZZ=ON, clang only):
# study_parser_fuzz feeds arbitrary bytes to parse_study_text under AddressSanitizer and
# UndefinedBehaviorSanitizer. scripts/test.sh runs it for a fixed time on the seed corpus
# (studies/*.toml and tests/fuzz/corpus/, inputs that once found a bug).
#
# It is built from the parser's own sources (no OpenMP, HDF5 or solvers needed), so the list
# below is what parse_study_text links against; a new dependency shows up as a link error.
# BLAS: the copula reader's positive-definiteness check (an Eigen Cholesky factorisation) goes
# to BLAS under EIGEN_USE_BLAS (cmake/Blas.cmake), as everywhere else.
#
# Two UBSan checks are off because they fire inside toml++ 3.3.0 (Debian 12) on malformed input,
# before buckle sees anything: `unreachable` (is_non_ascii_whitespace reaches
# TOML_UNREACHABLE for some code points, marzer/tomlplusplus#295, fixed upstream in 2026) and
# `vptr` (marzer/tomlplusplus#294). Everything else, ASan included, stays on.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "BUCKLE_BUILD_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang")
endif()
set(_parser_sources
    engine/study/study_definition.cc engine/study/study_parser.cc
    engine/study/toml_reader.cc engine/study/sweep_parser.cc engine/study/copula_parser.cc
    engine/study/study_overrides.cc
    engine/study/optimize_parser.cc engine/study/parameter_paths.cc engine/study/suggestion.cc
    engine/study/sweep_definition.cc engine/study/optimize_definition.cc
    engine/study/distributions.cc engine/model/beam_column_parameters.cc
    engine/model/invalid_parameter.cc engine/control/controller_parameters.cc
    engine/simulate/simulation_parameters.cc engine/simulate/load_ramp.cc)
list(TRANSFORM _parser_sources PREPEND ${PROJECT_SOURCE_DIR}/)
add_executable(study_parser_fuzz study_parser_fuzz.cc ${_parser_sources})
target_include_directories(study_parser_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize=unreachable,vptr
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_compile_options(study_parser_fuzz PRIVATE ${_fuzz_flags} -g)
target_link_options(study_parser_fuzz PRIVATE ${_fuzz_flags})
target_link_libraries(study_parser_fuzz PRIVATE Eigen3::Eigen tomlplusplus::tomlplusplus NLopt::nlopt buckle_blas)
