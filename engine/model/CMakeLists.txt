buckle_library(NAME model DEPS Eigen3::Eigen Spectra::Spectra buckle_cholmod buckle_blas)
