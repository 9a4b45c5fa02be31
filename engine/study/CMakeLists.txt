buckle_library(NAME study DEPS buckle_simulate buckle_io buckle_parallel tomlplusplus::tomlplusplus NLopt::nlopt OpenMP::OpenMP_CXX)
