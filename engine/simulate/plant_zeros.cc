#include "engine/simulate/plant_zeros.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/numerics/dense_eigenvalues.h"
#include "engine/numerics/numerical_failure.h"

extern "C" void dggevx_(const char* balanc, const char* jobvl, const char* jobvr, const char* sense, const int* n,
                        double* A, const int* lda, double* B, const int* ldb, double* alphar, double* alphai,
                        double* beta, double* vl, const int* ldvl, double* vr, const int* ldvr, int* ilo, int* ihi,
                        double* lscale, double* rscale, double* abnrm, double* bbnrm, double* rconde, double* rcondv,
                        double* work, const int* lwork, int* iwork, int* bwork, int* info);

namespace buckle::simulate {
namespace {

using cd = std::complex<double>;

// Relative closeness of a zero to a pole the channel does not see that marks it as that pole's
// decoupling zero (plant_zeros.h; the pencil's QZ gives such a zero to ~1e-5 relative).
constexpr double kCoincident = 1e-3;
// A channel sees a pole when its residue measure is at least this share of the larger one.
constexpr double kSeen = 1e-6;
// Finite generalized eigenvalues: |alpha / beta| below this multiple of ||A||_1.
constexpr double kFinite = 1e3;
// RHP zeros below this modulus [1/s] are refined on the transfer function (refined_zero).
constexpr double kRefineBelow = 1e5;
// The low-frequency model of the zeros (modal_zeros) keeps the modes below this [rad/s] whose
// residue is above kSeenResidue of the largest.
constexpr double kKeep = 1e6;
constexpr double kSeenResidue = 1e-9;

double norm_1(const Eigen::MatrixXd& A) { return A.cwiseAbs().colwise().sum().maxCoeff(); }

// A unit right eigenvector of M for the eigenvalue lambda by two steps of inverse iteration.
Eigen::VectorXcd eigenvector(const Eigen::MatrixXd& M, cd lambda) {
  const int n = static_cast<int>(M.rows());
  const double shift = 1e-10 * std::max(1.0, std::abs(lambda));
  const Eigen::MatrixXcd S = M.cast<cd>() - (lambda + shift) * Eigen::MatrixXcd::Identity(n, n);
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(S);
  Eigen::VectorXcd v = Eigen::VectorXcd::Ones(n);
  for (int k = 0; k < 3; ++k) {
    v = lu.solve(v);
    v.normalize();
  }
  return v;
}

// c^T (sI - A)^-1 b.
cd transfer(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& c, cd s) {
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXcd R = s * Eigen::MatrixXcd::Identity(n, n) - A.cast<cd>();
  return c.cast<cd>().dot(R.partialPivLu().solve(b.cast<cd>()));
}

// A zero of the pencil refined by the secant method on the transfer function itself (the pencil's
// QZ gives the structure's zeros near 1800 1/s to only ~1e-3 relative: ||A||_1 is ~1e7 there);
// the pencil's value where the iteration leaves its neighbourhood (1 % of |z|) or does not settle.
cd refined_zero(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& c, cd z0) {
  const bool real = z0.imag() == 0;
  cd x0 = z0, x1 = z0 * (1.0 + 1e-4);
  cd g0 = transfer(A, b, c, x0), g1 = transfer(A, b, c, x1);
  for (int k = 0; k < 30; ++k) {
    if (g1 == g0) break;
    cd x2 = x1 - g1 * (x1 - x0) / (g1 - g0);
    if (real) x2 = x2.real();
    if (!(std::abs(x2 - z0) <= 1e-2 * std::abs(z0))) return z0;
    if (std::abs(x2 - x1) <= 1e-13 * std::abs(x2)) return x2;
    x0 = x1;
    g0 = g1;
    x1 = x2;
    g1 = transfer(A, b, c, x1);
  }
  return std::abs(x1 - x0) <= 1e-9 * std::abs(x1) ? x1 : z0;
}

// The zeros of the channel's low-frequency model (plant_zeros.h): the modes with |lambda| <
// kKeep that the channel sees, G_r(s) = d + sum_i r_i / (s - lambda_i), d = G(0) + sum_i r_i /
// lambda_i (the rest's static response, from a solve with A), zeros = eig(Lambda - 1 r^T / d).
std::vector<cd> modal_zeros(const Eigen::MatrixXd& A, const Eigen::EigenSolver<Eigen::MatrixXd>& modes,
                            const Eigen::VectorXd& b, const Eigen::VectorXd& c) {
  const Eigen::VectorXcd& lambda = modes.eigenvalues();
  const Eigen::MatrixXcd& V = modes.eigenvectors();
  const Eigen::VectorXcd cV = V.transpose() * c.cast<cd>();                  // c^T v_i
  const Eigen::VectorXcd Wb = V.partialPivLu().solve(b.cast<cd>());         // (V^-1 b)_i
  std::vector<int> kept;
  double largest = 0;
  for (int i = 0; i < lambda.size(); ++i)
    if (std::abs(lambda(i)) < kKeep) largest = std::max(largest, std::abs(cV(i) * Wb(i)));
  for (int i = 0; i < lambda.size(); ++i)
    if (std::abs(lambda(i)) < kKeep && std::abs(cV(i) * Wb(i)) > kSeenResidue * largest) kept.push_back(i);
  const double G0 = -c.dot(A.partialPivLu().solve(b));
  cd d = G0;
  for (int i : kept) d += cV(i) * Wb(i) / lambda(i);
  const int k = static_cast<int>(kept.size());
  Eigen::MatrixXcd Z = Eigen::MatrixXcd::Zero(k, k);
  for (int a = 0; a < k; ++a) {
    Z(a, a) = lambda(kept[a]);
    for (int e = 0; e < k; ++e) Z(a, e) -= cV(kept[e]) * Wb(kept[e]) / d;
  }
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> zs(Z, false);
  std::vector<cd> zeros;
  for (int a = 0; a < k; ++a) {
    cd z = zs.eigenvalues()(a);
    if (std::abs(z.imag()) <= 1e-10 * std::abs(z)) z = z.real();  // conjugate symmetry is not enforced
    zeros.push_back(z);
  }
  return zeros;
}

}  // namespace

const char* to_string(Channel c) { return c == Channel::symmetric ? "symmetric" : "antisymmetric"; }

std::vector<cd> invariant_zeros(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& c) {
  const int n = static_cast<int>(A.rows());
  const double a = std::max(norm_1(A), 1e-300);
  const int N = n + 1;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(N, N), Q = Eigen::MatrixXd::Zero(N, N);
  P.topLeftCorner(n, n) = A;
  P.topRightCorner(n, 1) = b * (a / std::max(b.norm(), 1e-300));
  P.bottomLeftCorner(1, n) = c.transpose() * (a / std::max(c.norm(), 1e-300));
  Q.topLeftCorner(n, n).setIdentity();
  std::vector<double> ar(N), ai(N), be(N), lscale(N), rscale(N), rconde(1), rcondv(1);
  std::vector<int> iwork(N + 6), bwork(N);
  double vl = 0, vr = 0, abnrm = 0, bbnrm = 0, query = 0;
  int ilo = 0, ihi = 0, info = 0, one = 1, lwork = -1;
  dggevx_("B", "N", "N", "N", &N, P.data(), &N, Q.data(), &N, ar.data(), ai.data(), be.data(), &vl, &one, &vr, &one,
          &ilo, &ihi, lscale.data(), rscale.data(), &abnrm, &bbnrm, rconde.data(), rcondv.data(), &query, &lwork,
          iwork.data(), bwork.data(), &info);
  lwork = std::max(static_cast<int>(query), 6 * N);
  std::vector<double> work(lwork);
  dggevx_("B", "N", "N", "N", &N, P.data(), &N, Q.data(), &N, ar.data(), ai.data(), be.data(), &vl, &one, &vr, &one,
          &ilo, &ihi, lscale.data(), rscale.data(), &abnrm, &bbnrm, rconde.data(), rcondv.data(), work.data(), &lwork,
          iwork.data(), bwork.data(), &info);
  if (info != 0) throw numerics::NumericalFailure("dggevx failed on the system pencil (info " + std::to_string(info) + ")");
  std::vector<cd> zeros;
  for (int k = 0; k < N; ++k) {
    const cd alpha(ar[k], ai[k]);
    if (std::abs(alpha) < kFinite * a * std::abs(be[k])) zeros.push_back(alpha / be[k]);
  }
  return zeros;
}

std::vector<ChannelPolesZeros> channel_poles_zeros(const PlanarPlant& plant, double F) {
  const Eigen::MatrixXd A = plant.system_matrix(F);
  const Eigen::MatrixXd Bu = plant.B.leftCols(2);
  const Eigen::MatrixXd C = plant.C_out.topRows(2);
  const Eigen::Vector2d sym(1.0, 1.0), anti(1.0, -1.0);
  const Eigen::VectorXd b[2] = {Bu * sym, Bu * anti};
  const Eigen::VectorXd c[2] = {C.transpose() * sym, C.transpose() * anti};

  // The RHP eigenvalues of A and which channel sees each.
  const Eigen::VectorXcd ev = dense_eigenvalues(A);
  std::vector<cd> rhp;
  for (int k = 0; k < ev.size(); ++k)
    if (ev(k).real() > 0 && ev(k).imag() >= 0) rhp.push_back(ev(k));
  std::vector<ChannelPolesZeros> out(2);
  out[0].channel = Channel::symmetric;
  out[1].channel = Channel::antisymmetric;
  const Eigen::MatrixXd At = A.transpose();
  std::vector<cd> unseen[2];  // RHP poles a channel does not see: its zeros there are decoupling zeros
  for (const cd& p : rhp) {
    const Eigen::VectorXcd v = eigenvector(A, p);
    const Eigen::VectorXcd w = eigenvector(At, std::conj(p));  // w^H A = p w^H (A real: A^T w = conj(p) w)
    const double wv = std::abs(w.dot(v));  // w^H v (Eigen's dot conjugates the first argument)
    double measure[2];
    for (int ch = 0; ch < 2; ++ch)
      measure[ch] = std::abs(c[ch].cast<cd>().dot(v)) * std::abs(w.dot(b[ch].cast<cd>())) /
                    (std::max(wv, 1e-300) * c[ch].norm() * b[ch].norm());
    const double top = std::max(measure[0], measure[1]);
    for (int ch = 0; ch < 2; ++ch) {
      if (!(measure[ch] >= kSeen * top)) {
        unseen[ch].push_back(p);
        continue;
      }
      out[ch].rhp_poles.push_back(p);
      if (p.imag() != 0) out[ch].rhp_poles.push_back(std::conj(p));
    }
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> modes(A, true);
  for (int ch = 0; ch < 2; ++ch) {
    for (cd z : modal_zeros(A, modes, b[ch], c[ch])) {
      if (!(z.real() > 0)) continue;
      if (std::abs(z) < kRefineBelow) z = refined_zero(A, b[ch], c[ch], z);
      bool decoupling = false;
      for (const cd& p : unseen[ch])
        decoupling = decoupling || std::abs(z - p) <= kCoincident * std::abs(p) ||
                     std::abs(z - std::conj(p)) <= kCoincident * std::abs(p);
      if (!decoupling) out[ch].rhp_zeros.push_back(z);
    }
    std::sort(out[ch].rhp_poles.begin(), out[ch].rhp_poles.end(),
              [](cd x, cd y) { return x.real() != y.real() ? x.real() > y.real() : x.imag() > y.imag(); });
    std::sort(out[ch].rhp_zeros.begin(), out[ch].rhp_zeros.end(),
              [](cd x, cd y) { return x.real() != y.real() ? x.real() < y.real() : x.imag() > y.imag(); });
  }
  return out;
}

double sensitivity_floor(const ChannelPolesZeros& ch, double tau) {
  double delay = 1.0;
  for (const cd& p : ch.rhp_poles) delay *= std::exp(p.real() * tau);
  double zero_pole = 1.0;
  for (const cd& z : ch.rhp_zeros) {
    double f = 1.0;
    for (const cd& p : ch.rhp_poles) f *= std::abs(z + std::conj(p)) / std::abs(z - p);
    zero_pole = std::max(zero_pole, f);
  }
  return zero_pole * delay;
}

double loop_delay_s(double delay_samples, double T) { return (delay_samples + 0.5) * T; }

}  // namespace buckle::simulate
