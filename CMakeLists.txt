cmake_minimum_required(VERSION 3.25)
project(buckle VERSION 0.1.0 LANGUAGES C CXX)

# buckle: active buckling control studies (Schaeffner & Platz 2016).
# Build: cmake --preset default && cmake --build --preset default  ->  build/bin/buckle

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(BUCKLE_WARNINGS_AS_ERRORS "Treat warnings in buckle's own code as errors" OFF)
option(BUCKLE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BUCKLE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(BUCKLE_WITH_MPI "Build MPI support (OpenMPI)" OFF)
option(BUCKLE_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
# The Python module `buckle` (python/, pybind11): on by default where pybind11 and the headers
# of Debian's /usr/bin/python3 are found; <build>/python/buckle*.so.
option(BUCKLE_BUILD_PYTHON "Build the Python module (pybind11) into <build>/python" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ---- dependencies (all from Debian packages; nothing is downloaded) ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(NLopt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spectra REQUIRED)
find_package(Boost 1.71 REQUIRED)  # header-only: boost/random/sobol.hpp (engine/sampling)
include(cmake/Blas.cmake)
include(cmake/FindCholmod.cmake)
# MPI (Debian: libopenmpi-dev openmpi-bin; scripts/setup.sh with BUCKLE_WITH_MPI=1). The code
# paths are compiled in with BUCKLE_WITH_MPI defined (engine/parallel/CMakeLists.txt).
if(BUCKLE_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

if(BUCKLE_BUILD_PYTHON)
  # Debian's interpreter, not the first python3 on PATH (pyenv, conda, a venv).
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
  if(Python3_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG)
  endif()
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(STATUS "buckle: Python module not built (needs pybind11-dev, python3-dev, python3-numpy)")
    set(BUCKLE_BUILD_PYTHON OFF)
  else()
    message(STATUS "buckle: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")
  endif()
endif()

# Eigen must never start its own OpenMP threads: buckle parallelises over samples, and a
# nested parallel GEMM would oversubscribe the cores and make timings (not results) erratic.
add_compile_definitions(EIGEN_DONT_PARALLELIZE)

# Warnings for our targets only (third-party headers are SYSTEM includes).
add_library(buckle_warnings INTERFACE)
target_compile_options(buckle_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(BUCKLE_WARNINGS_AS_ERRORS)
  target_compile_options(buckle_warnings INTERFACE -Werror)
endif()

# Version and git commit baked into the binary (for --version and result files).
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE BUCKLE_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT BUCKLE_GIT_COMMIT)
  set(BUCKLE_GIT_COMMIT "unknown")
endif()

include(cmake/BuckleLibrary.cmake)
add_subdirectory(engine)

if(BUCKLE_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(BUCKLE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(BUCKLE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(BUCKLE_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
