# engine/numerics: generic numerical kernels (matrix exponential, dense and sparse eigenvalues,
# Hessenberg solves, inverse iteration, weighted sums, the CARE, the random streams); no other
# folder of buckle.
buckle_library(NAME numerics DEPS Eigen3::Eigen Spectra::Spectra buckle_cholmod buckle_blas)
