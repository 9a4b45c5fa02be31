#include "engine/control/linear_controller.h"

#include <stdexcept>

namespace buckle::control {
namespace {

template <class M>
bool same(const M& a, const M& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a == b;
}

bool same(const PlaneLaw& a, const PlaneLaw& b) {
  if (a.blocks.size() != b.blocks.size()) return false;
  for (size_t j = 0; j < a.blocks.size(); ++j)
    if (!same_block(a.blocks[j], b.blocks[j])) return false;
  return true;
}

template <class M>
M mix(const M& a, const M& b, double w) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    throw std::invalid_argument("interpolate: controller laws of different sizes");
  return (1.0 - w) * a + w * b;
}

LinearBlock mix(const LinearBlock& a, const LinearBlock& b, double w) {
  if (same_block(a, b)) return a;
  LinearBlock m;
  m.A = mix(a.A, b.A, w);
  m.B = mix(a.B, b.B, w);
  m.C = mix(a.C, b.C, w);
  m.D = mix(a.D, b.D, w);
  m.S = mix(a.S, b.S, w);
  m.s = mix(a.s, b.s, w);
  return m;
}

}  // namespace

bool same_block(const LinearBlock& a, const LinearBlock& b) {
  return same(a.A, b.A) && same(a.B, b.B) && same(a.C, b.C) && same(a.D, b.D) && same(a.S, b.S) &&
         same(a.s, b.s);
}

int PlaneLaw::states() const {
  int n = 0;
  for (const LinearBlock& b : blocks) n += b.states();
  return n;
}

// The products below are of a few rows and may have a zero dimension (a block without states):
// coefficient loops, not BLAS (which refuses a leading dimension of 0).
StateSpace composed(const PlaneLaw& law) {
  if (law.blocks.empty()) throw std::invalid_argument("composed: a law without blocks");
  StateSpace s = law.blocks.front();
  for (size_t j = 1; j < law.blocks.size(); ++j) {
    const StateSpace& b = law.blocks[j];
    const int n = s.states(), m = b.states();
    StateSpace t;
    t.A = Eigen::MatrixXd::Zero(n + m, n + m);
    t.A.topLeftCorner(n, n) = s.A;
    t.A.bottomLeftCorner(m, n) = b.B.lazyProduct(s.C);
    t.A.bottomRightCorner(m, m) = b.A;
    t.B.resize(n + m, s.B.cols());
    t.B << s.B, b.B.lazyProduct(s.D);
    t.C.resize(b.C.rows(), n + m);
    t.C << b.D.lazyProduct(s.C), b.C;
    t.D = b.D.lazyProduct(s.D);
    s = std::move(t);
  }
  return s;
}

Eigen::VectorXd start_state(const PlaneLaw& law, const Eigen::VectorXd& in0) {
  Eigen::VectorXd x(law.states());
  Eigen::VectorXd in = in0;
  int offset = 0;
  for (const LinearBlock& b : law.blocks) {
    const int n = b.states();
    const Eigen::VectorXd x0 = b.S.lazyProduct(in).cwiseQuotient(b.s);
    x.segment(offset, n) = x0;
    offset += n;
    Eigen::VectorXd out = b.C.lazyProduct(x0) + b.D.lazyProduct(in);  // not into `in`: a lazy product
    in = std::move(out);                                                // would read it while resizing it
  }
  return x;
}

bool planes_identical(const LinearController& c) { return same(c.planes[0], c.planes[1]); }

bool same_law(const LinearController& a, const LinearController& b) {
  return a.domain == b.domain && same(a.planes[0], b.planes[0]) && same(a.planes[1], b.planes[1]);
}

LinearController interpolate(const LinearController& a, const LinearController& b, double w) {
  if (a.domain != b.domain) throw std::invalid_argument("interpolate: controller laws of different domains");
  LinearController c;
  c.domain = a.domain;
  c.load_N = (1.0 - w) * a.load_N + w * b.load_N;
  for (int p = 0; p < 2; ++p) {
    const PlaneLaw &x = a.planes[p], &y = b.planes[p];
    if (x.blocks.size() != y.blocks.size())
      throw std::invalid_argument("interpolate: controller laws of different block structure");
    for (size_t j = 0; j < x.blocks.size(); ++j) c.planes[p].blocks.push_back(mix(x.blocks[j], y.blocks[j], w));
  }
  return c;
}

}  // namespace buckle::control
