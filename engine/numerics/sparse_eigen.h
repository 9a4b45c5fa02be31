#pragma once
// Lowest generalized eigenpairs of sparse symmetric pencils, as needed for natural frequencies
// (K_e x = omega^2 M x) and buckling loads (K_e x = F K_g x, eq. 25).
//
// Method: with K symmetric positive definite and B symmetric positive semi-definite, the lowest
// lambda of K x = lambda B x are the largest mu = 1/lambda of B x = mu K x. That pencil is solved
// by implicitly restarted Lanczos in the K inner product (Spectra, regular-inverse mode) with
// K^-1 applied through one sparse Cholesky factorisation (CHOLMOD). This is shift-invert about
// sigma = 0; eigenvalues with B x = 0 (lambda = infinity, e.g. the unloaded extensions under
// K_g) map to mu = 0 and are never returned.

#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace buckle::model {

struct GeneralizedEigenpairs {
  Eigen::VectorXd values;   // [k] ascending lambda
  Eigen::MatrixXd vectors;  // [n x k] columns normalised to x^T B x = 1, signed by sign_convention()
};

// The sign convention of every eigenvector buckle returns: sum_i (i + 1) x_i > 0 (a fixed
// ramp weight, so mirror-symmetric structures, whose modes have entries of equal magnitude and
// opposite sign, still get one reproducible sign from both the sparse and the dense solver).
void apply_sign_convention(Eigen::Ref<Eigen::VectorXd> x);

// Throws std::runtime_error if K is not positive definite (for the beam: supports leave it
// free) or if Lanczos does not converge. Requires 1 <= count < K.rows().
GeneralizedEigenpairs lowest_generalized_eigenpairs(const Eigen::SparseMatrix<double>& K,
                                                     const Eigen::SparseMatrix<double>& B,
                                                     int count);

// Largest lambda of A x = lambda B x with B symmetric positive definite (e.g. the highest
// omega^2 of K_e x = omega^2 M x), by Lanczos with B^-1 from CHOLMOD.
double largest_generalized_eigenvalue(const Eigen::SparseMatrix<double>& A,
                                      const Eigen::SparseMatrix<double>& B);

// Dense reference (LAPACK-style QR on the full pencil via Eigen), used as the test oracle and
// for small pencils. Same contract as above.
GeneralizedEigenpairs lowest_generalized_eigenpairs_dense(const Eigen::MatrixXd& K,
                                                           const Eigen::MatrixXd& B, int count);

}  // namespace buckle::model
