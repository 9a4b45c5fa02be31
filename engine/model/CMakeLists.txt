buckle_library(NAME model DEPS buckle_numerics Eigen3::Eigen buckle_cholmod buckle_blas)
