buckle_library(NAME simulate DEPS buckle_control OpenMP::OpenMP_CXX)
