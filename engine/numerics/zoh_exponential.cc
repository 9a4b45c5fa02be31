#include "engine/numerics/zoh_exponential.h"
#include "engine/numerics/numerical_failure.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace buckle::simulate {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Coefficients b_0..b_13 of the Pade approximant r13 (Higham 2005).
constexpr double kB[] = {64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
                         129060195264000.0,   10559470521600.0,    670442572800.0,     33522128640.0,
                         1323241920.0,        40840800.0,          960960.0,           16380.0,
                         182.0,               1.0};

// The rows of a square X split into those with at most one non-zero entry (value, column) and
// the others (gathered, for one dgemm).
struct RowSplit {
  std::vector<Index> sparse_rows, sparse_columns;  // column -1: an all-zero row
  std::vector<double> sparse_values;
  std::vector<Index> dense_rows;
  MatrixXd dense;  // [dense_rows x n]

  void scale(double factor) {  // the split of factor X
    for (double& v : sparse_values) v *= factor;
    dense *= factor;
  }
};

RowSplit split_rows(const MatrixXd& X) {
  RowSplit s;
  for (Index i = 0; i < X.rows(); ++i) {
    Index count = 0, column = -1;
    for (Index j = 0; j < X.cols() && count < 2; ++j)
      if (X(i, j) != 0.0) {
        ++count;
        column = j;
      }
    if (count < 2) {
      s.sparse_rows.push_back(i);
      s.sparse_columns.push_back(column);
      s.sparse_values.push_back(column < 0 ? 0.0 : X(i, column));
    } else {
      s.dense_rows.push_back(i);
    }
  }
  s.dense.resize(static_cast<Index>(s.dense_rows.size()), X.cols());
  for (size_t k = 0; k < s.dense_rows.size(); ++k) s.dense.row(static_cast<Index>(k)) = X.row(s.dense_rows[k]);
  return s;
}

// P = X M with X given by its row split.
MatrixXd times(const RowSplit& X, const MatrixXd& M) {
  MatrixXd P(M.rows(), M.cols());
  const MatrixXd D = X.dense * M;
  for (Index c = 0; c < M.cols(); ++c) {
    for (size_t k = 0; k < X.sparse_rows.size(); ++k) {
      const Index j = X.sparse_columns[k];
      P(X.sparse_rows[k], c) = j < 0 ? 0.0 : X.sparse_values[k] * M(j, c);
    }
    for (size_t k = 0; k < X.dense_rows.size(); ++k) P(X.dense_rows[k], c) = D(static_cast<Index>(k), c);
  }
  return P;
}

// ||M||_1: the largest absolute column sum (of [X^k, X^(k-1) Y]: ||Z^k||_1).
double norm_1(const MatrixXd& M) { return M.size() == 0 ? 0.0 : M.cwiseAbs().colwise().sum().maxCoeff(); }

// The squaring count of Al-Mohy & Higham 2009 (Algorithm 5.1, as scipy.linalg.expm) for r13
// and Z = [X Y; 0 0] with ||Z^k||_1 = max(||X^k||_1, ||X^(k-1) Y||_1) known for k = 2, 4, 6.
// d_k = ||Z^k||^(1/k); instead of the paper's estimates of ||Z^8|| and ||Z^10||, their
// submultiplicative upper bounds ||Z^6|| ||Z^2|| and ||Z^6|| ||Z^4|| are used, so s is never
// below what the bound needs. Then s grows by the paper's ell(2^-s Z) (with an upper bound on
// || |Z|^27 ||, below) until r13's error bound relative to ||Z|| is below u.
int squarings(const MatrixXd& Z1, Index n, double z2, double z4, double z6) {
  constexpr double kTheta13 = 4.25;                                      // Al-Mohy & Higham 2009, Alg. 5.1
  constexpr double kC27 = 1.0 / 113250775606021113483283660800000000.0;  // |c_27| of r13's error series
  const double d6 = std::pow(z6, 1.0 / 6), d8 = std::pow(z6 * z2, 1.0 / 8), d10 = std::pow(z6 * z4, 1.0 / 10);
  const double eta = std::min(std::max(d6, d8), std::max(d8, d10));
  if (!std::isfinite(eta)) throw numerics::NumericalFailure("zero_order_hold: ||A T|| too large for scaling and squaring");
  if (eta == 0) return 0;  // Z^6 = 0: r13 is exact
  int s = std::max(0, static_cast<int>(std::ceil(std::log2(eta / kTheta13))));
  // ell: alpha = |c_27| || |2^-s Z|^27 ||_1 / ||2^-s Z||_1; s grows by ceil(log2(alpha / u) / 26).
  // || |Z|^27 ||_1 is bounded by || |Z|^3 ||_1^9 (submultiplicative; an upper bound can only add
  // squarings): 3 products with a row vector instead of 27. For the truth plant log2(alpha / u)
  // is -10 with the bound (-17 exact), far from adding one. 1^T |Z|^k = [v |X|, v |Y|] with
  // v = 1^T |X|^(k-1), normalised at each step (log2 summed) so that nothing overflows.
  const MatrixXd Z_abs = Z1.cwiseAbs() * std::ldexp(1.0, -s);
  Eigen::RowVectorXd v = Eigen::RowVectorXd::Ones(n), w(Z1.cols());
  double log2_power = 0;  // log2 || |Z|^3 ||_1
  for (int k = 0; k < 3; ++k) {
    w.noalias() = v * Z_abs;
    const double top = w.maxCoeff();
    if (top == 0) return s;  // |Z| nilpotent
    log2_power += std::log2(top);
    v = w.head(n) / top;
  }
  log2_power *= 9;  // log2 of the bound on || |Z|^27 ||_1
  const double log2_alpha_over_u = std::log2(kC27) + log2_power - std::log2(norm_1(Z1) * std::ldexp(1.0, -s)) + 53;
  return s + std::max(0, static_cast<int>(std::ceil(log2_alpha_over_u / 26.0)));
}

}  // namespace

ZeroOrderHold zero_order_hold(const MatrixXd& A, const MatrixXd& B, double T) {
  const Index n = A.rows(), m = B.cols();
  // Z^k is carried as its top block row [X^k, X^(k-1) Y] (n x (n + m)); then
  // X^a [X^b, X^(b-1) Y] = [X^(a+b), X^(a+b-1) Y] is one product with m extra columns.
  MatrixXd Z1(n, n + m);
  Z1 << A * T, B * T;
  if (!Z1.allFinite()) return {MatrixXd::Constant(n, n, kNaN), MatrixXd::Constant(n, m, kNaN)};
  // Powers of the unscaled Z, then scaled by 2^(-k s): exact, the same bits as the powers of
  // 2^-s Z (barring underflow to subnormals).
  RowSplit X1 = split_rows(Z1.leftCols(n));
  MatrixXd Z2 = times(X1, Z1);
  MatrixXd Z4 = Z2.leftCols(n) * Z2;
  MatrixXd Z6 = Z4.leftCols(n) * Z2;
  const int s = squarings(Z1, n, norm_1(Z2), norm_1(Z4), norm_1(Z6));
  Z1 *= std::ldexp(1.0, -s);
  X1.scale(std::ldexp(1.0, -s));
  Z2 *= std::ldexp(1.0, -2 * s);
  Z4 *= std::ldexp(1.0, -4 * s);
  Z6 *= std::ldexp(1.0, -6 * s);

  // Odd part U = Z O, O = Z^6 (b13 Z^6 + b11 Z^4 + b9 Z^2) + b7 Z^6 + b5 Z^4 + b3 Z^2 + b1 I:
  // with O = [O_X, o; 0, b1 I], Z O = [X O_X, X o + b1 Y; 0, 0].
  MatrixXd O = Z6.leftCols(n) * (kB[13] * Z6 + kB[11] * Z4 + kB[9] * Z2);
  O += kB[7] * Z6 + kB[5] * Z4 + kB[3] * Z2;
  O.leftCols(n).diagonal().array() += kB[1];
  MatrixXd U = times(X1, O);
  U.rightCols(m) += kB[1] * Z1.rightCols(m);
  // Even part V = Z^6 (b12 Z^6 + b10 Z^4 + b8 Z^2) + b6 Z^6 + b4 Z^4 + b2 Z^2 + b0 I, X block
  // only (its Y block cancels below).
  MatrixXd V = Z6.leftCols(n) * (kB[12] * Z6.leftCols(n) + kB[10] * Z4.leftCols(n) + kB[8] * Z2.leftCols(n));
  V += kB[6] * Z6.leftCols(n) + kB[4] * Z4.leftCols(n) + kB[2] * Z2.leftCols(n);
  V.diagonal().array() += kB[0];

  // r13(Z) = (V - U)^-1 (V + U) = [R, r; 0, I] with (V_X - U_X) R = V_X + U_X and
  // (V_X - U_X) r = (v + u) - (v - u) = 2 u.
  MatrixXd rhs(n, n + m);
  rhs.leftCols(n) = V + U.leftCols(n);
  rhs.rightCols(m) = 2.0 * U.rightCols(m);
  MatrixXd ER = (V - U.leftCols(n)).partialPivLu().solve(rhs);
  if (!ER.allFinite()) throw numerics::NumericalFailure("zero_order_hold: singular Pade denominator");

  // Undo the scaling: [R r; 0 I]^2 = [R^2, R r + r; 0 I] = [R [R r] + [0 r]], s times.
  MatrixXd square(n, n + m);
  for (int k = 0; k < s; ++k) {
    square.noalias() = ER.leftCols(n) * ER;
    square.rightCols(m) += ER.rightCols(m);
    ER.swap(square);
  }
  return {ER.leftCols(n), ER.rightCols(m)};
}

}  // namespace buckle::simulate
