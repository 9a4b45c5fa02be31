// CARE solver cost (engine/control/care.h) on the 12-state integral-LQR design model: one solve,
// and a 701-load gain schedule (0 .. 3500 N in 5 N steps) as the engine runs it per design.
// Goal (issue): 701 CAREs of size 12 in under 100 ms on one core.
//   build/bin/care_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// The model is the paper-like one of tests/control/care_test.cc and
// tests/control/octave/care_reference.m (modes at 200 / 557 Hz, 4 integral states).

#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "engine/control/care.h"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct System {
  MatrixXd A, B, Q, R;
};

System paper_like(double F_N) {
  const double w1s = 1.586e6, w2s = 1.227e7;
  const double d1 = 2 * 0.015 * std::sqrt(w1s), d2 = 2 * 0.0045 * std::sqrt(w2s);
  const double kg1 = w1s / 3206, kg2 = w2s / 12000, c = 40;
  MatrixXd Kg(4, 4);
  Kg << kg1, 0, c, 0, 0, kg1, 0, c, c, 0, kg2, 0, 0, c, 0, kg2;
  const VectorXd omega_squared = (VectorXd(4) << w1s, w1s, w2s, w2s).finished();
  const VectorXd damping = (VectorXd(4) << d1, d1, d2, d2).finished();
  System s;
  s.A = MatrixXd::Zero(12, 12);
  s.A.block(0, 4, 4, 4).setIdentity();
  s.A.block(4, 0, 4, 4) = -MatrixXd(omega_squared.asDiagonal()) + F_N * Kg;
  s.A.block(4, 4, 4, 4) = -MatrixXd(damping.asDiagonal());
  s.A.block(8, 0, 4, 4).setIdentity();
  MatrixXd Bq(4, 4);
  Bq << 0.14, -0.12, 0, 0, 0, 0, 0.13, -0.11, 0.06, 0.09, 0, 0, 0, 0, 0.08, 0.07;
  s.B = MatrixXd::Zero(12, 4);
  s.B.block(4, 0, 4, 4) = Bq;
  s.Q = MatrixXd::Zero(12, 12);
  s.Q.diagonal() << 1e10, 1e10, 1e8, 1e8, 1, 1, 1, 1, 1e12, 1e12, 1e10, 1e10;
  s.R = MatrixXd::Identity(4, 4);
  return s;
}

// One 12 x 12 CARE (paper-like model at 2000 N; the Newton refinement step runs, as it does
// for every load of this model).
void BM_Care12(benchmark::State& state) {
  const System s = paper_like(2000.0);
  for (auto _ : state) {
    buckle::control::CareResult r = buckle::control::solve_care(s.A, s.B, s.Q, s.R);
    if (r.status != buckle::control::CareStatus::ok) throw std::runtime_error(r.message);
    benchmark::DoNotOptimize(r.K.data());
  }
}
BENCHMARK(BM_Care12)->Unit(benchmark::kMicrosecond);

// The same without the Newton step (what the Schur method alone costs).
void BM_Care12NoNewton(benchmark::State& state) {
  const System s = paper_like(2000.0);
  buckle::control::CareOptions options;
  options.refine_above = INFINITY;
  for (auto _ : state) {
    buckle::control::CareResult r = buckle::control::solve_care(s.A, s.B, s.Q, s.R, options);
    benchmark::DoNotOptimize(r.K.data());
  }
}
BENCHMARK(BM_Care12NoNewton)->Unit(benchmark::kMicrosecond);

// A generic well-conditioned 12 x 4 system (no Newton step needed).
void BM_Care12Generic(benchmark::State& state) {
  Eigen::MatrixXd A = MatrixXd::Random(12, 12), B = MatrixXd::Random(12, 4);
  const MatrixXd Q = MatrixXd::Identity(12, 12), R = MatrixXd::Identity(4, 4);
  for (auto _ : state) {
    buckle::control::CareResult r = buckle::control::solve_care(A, B, Q, R);
    if (r.status != buckle::control::CareStatus::ok) throw std::runtime_error(r.message);
    benchmark::DoNotOptimize(r.K.data());
  }
}
BENCHMARK(BM_Care12Generic)->Unit(benchmark::kMicrosecond);

// 701 loads, 0 .. 3500 N in 5 N steps (model assembly outside the timed loop).
void BM_Care12Schedule701(benchmark::State& state) {
  std::vector<System> systems;
  for (int k = 0; k <= 700; ++k) systems.push_back(paper_like(5.0 * k));
  for (auto _ : state) {
    for (const System& s : systems) {
      buckle::control::CareResult r = buckle::control::solve_care(s.A, s.B, s.Q, s.R);
      if (r.status != buckle::control::CareStatus::ok) throw std::runtime_error(r.message);
      benchmark::DoNotOptimize(r.K.data());
    }
  }
}
BENCHMARK(BM_Care12Schedule701)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
