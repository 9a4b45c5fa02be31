buckle_library(NAME study DEPS buckle_simulate buckle_io tomlplusplus::tomlplusplus NLopt::nlopt OpenMP::OpenMP_CXX)
