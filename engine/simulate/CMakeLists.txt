buckle_library(NAME simulate DEPS buckle_control buckle_numerics OpenMP::OpenMP_CXX)
