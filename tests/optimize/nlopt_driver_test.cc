// Tests of engine/optimize/nlopt_driver (maximize): every algorithm `buckle optimize` documents
// reaches the known maximum of smooth test functions, the seed makes a run repeatable, the
// evaluation budget and the stop predicate are honoured exactly, bad problems are refused.
//
// Test functions (maxima known in closed form):
//  - bowl: three variables, a = log10(v1) - 4.3 (v1 in [1e2, 1e6], log scale), b = log10(v2) -
//    2.2 (v2 in [10, 1e3], log scale), c = (v3 - 3) / 2 (v3 in [0, 10], linear);
//    f = -(a^2 + a b + 2 b^2 + c^2), a concave quadratic (Hessian positive definite: the a-b
//    block [[1, 1/2], [1/2, 2]] has eigenvalues 1.5 -+ 0.71 > 0), coupled so that no search
//    along the axes alone is exact; maximum f = 0 at v = (10^4.3, 10^2.2, 3).
//  - negative Rosenbrock in two linear variables on [-2, 2]^2: f = -(100 (y - x^2)^2 + (1 - x)^2),
//    maximum 0 at (1, 1) at the end of a curved valley (the hard case for local methods).
// Tolerances are on the search coordinates (log10 for log-scale variables) and on f; each
// algorithm gets the evaluation budget stated in its row.

#include "engine/optimize/nlopt_driver.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace buckle::study {
namespace {

NloptProblem bowl_problem() {
  NloptProblem p;
  p.variables = {NloptVariable{1e2, 1e6, 1e3, true}, NloptVariable{10.0, 1e3, 500.0, true},
                 NloptVariable{0.0, 10.0, 8.0, false}};
  return p;
}
const std::vector<double> kBowlArgmax = {4.3, 2.2, 3.0};  // search coordinates

double bowl(const std::vector<double>& v) {
  const double a = std::log10(v[0]) - 4.3, b = std::log10(v[1]) - 2.2, c = (v[2] - 3.0) / 2.0;
  return -(a * a + a * b + 2 * b * b + c * c);
}

NloptProblem rosenbrock_problem() {
  NloptProblem p;
  p.variables = {NloptVariable{-2.0, 2.0, -1.2, false}, NloptVariable{-2.0, 2.0, 1.0, false}};
  return p;
}

double rosenbrock(const std::vector<double>& v) {
  const double x = v[0], y = v[1];
  return -(100 * (y - x * x) * (y - x * x) + (1 - x) * (1 - x));
}

// Counts the evaluations and keeps the points seen.
struct Recorder {
  double (*f)(const std::vector<double>&);
  std::vector<std::vector<double>> points;
  std::vector<double> values;
  NloptObjective objective() {
    return [this](const std::vector<double>& v) {
      points.push_back(v);
      values.push_back(f(v));
      return values.back();
    };
  }
};

struct Case {
  const char* algorithm;
  const char* local_algorithm;
  int max_evaluations;
  double x_tolerance;     // NLopt's stop rule (0: the budget only)
  double tolerance;       // accepted |search coordinate - argmax| per variable
  double f_tolerance;     // accepted f_max - f(best)
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.algorithm; }

class EveryAlgorithm : public ::testing::TestWithParam<Case> {};

TEST_P(EveryAlgorithm, FindsTheMaximumOfTheMixedScaleBowl) {
  const Case& c = GetParam();
  NloptProblem p = bowl_problem();
  p.algorithm = c.algorithm;
  p.local_algorithm = c.local_algorithm;
  p.max_evaluations = c.max_evaluations;
  p.x_tolerance = c.x_tolerance;
  p.seed = 3;
  Recorder r{bowl, {}, {}};
  const NloptOutcome o = maximize(p, r.objective());
  ASSERT_GE(o.best_index, 0);
  EXPECT_LE(o.evaluations, c.max_evaluations);
  EXPECT_EQ(o.evaluations, static_cast<int>(r.points.size()));
  for (size_t j = 0; j < kBowlArgmax.size(); ++j)
    EXPECT_NEAR(to_search(p.variables[j], o.best_values[j]), kBowlArgmax[j], c.tolerance)
        << c.algorithm << " variable " << j << " after " << o.evaluations << " evaluations (" << o.result << ")";
  EXPECT_GT(o.best_objective, -c.f_tolerance);
  // Every point lies in the bounds (physical values).
  for (const auto& v : r.points)
    for (size_t j = 0; j < v.size(); ++j) {
      EXPECT_GE(v[j], p.variables[j].low * (1 - 1e-12));
      EXPECT_LE(v[j], p.variables[j].high * (1 + 1e-12));
    }
}

// Local methods stop on the x tolerance (1e-8 relative, ~4e-8 in log10 v1) and must be within
// 1e-6; the global ones run their budget: DIRECT_L subdivides boxes (1e-5), CRS2 refines a
// random population with local mutations (1e-6), MLSL runs BOBYQA from Sobol points (1e-6),
// ISRES is an evolution strategy without local refinement and converges slowly (3e-2).
INSTANTIATE_TEST_SUITE_P(
    NloptDriver, EveryAlgorithm,
    ::testing::Values(Case{"LN_BOBYQA", "", 300, 1e-8, 1e-6, 1e-10},
                      Case{"LN_COBYLA", "", 400, 1e-8, 1e-6, 1e-10},
                      Case{"LN_NELDERMEAD", "", 600, 1e-8, 1e-6, 1e-10},
                      Case{"LN_SBPLX", "", 600, 1e-8, 1e-6, 1e-10},
                      Case{"GN_DIRECT_L", "", 1500, 0, 1e-5, 1e-9},
                      Case{"GN_CRS2_LM", "", 3000, 0, 1e-6, 1e-10},
                      Case{"GN_ISRES", "", 6000, 0, 3e-2, 2e-4},
                      Case{"GN_MLSL_LDS", "LN_BOBYQA", 1500, 1e-8, 1e-6, 1e-10}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.algorithm); });

TEST(NloptDriver, LocalMethodsFollowTheRosenbrockValley) {
  for (const char* name : {"LN_BOBYQA", "LN_SBPLX", "LN_NELDERMEAD"}) {
    NloptProblem p = rosenbrock_problem();
    p.algorithm = name;
    p.max_evaluations = 3000;
    p.x_tolerance = 1e-10;
    Recorder r{rosenbrock, {}, {}};
    const NloptOutcome o = maximize(p, r.objective());
    EXPECT_NEAR(o.best_values[0], 1.0, 1e-3) << name << " " << o.result;
    EXPECT_NEAR(o.best_values[1], 1.0, 2e-3) << name << " " << o.result;
    EXPECT_GT(o.best_objective, -1e-6) << name;
  }
}

TEST(NloptDriver, ObjectiveSeesPhysicalValuesOfLogScaleVariables) {
  // DIRECT evaluates the centre of the search box first: on a log scale the geometric mean of
  // the bounds (1e4 for [1e2, 1e6], 100 for [10, 1e3]), on a linear one the midpoint (5).
  NloptProblem p = bowl_problem();
  p.algorithm = "GN_DIRECT_L";
  p.max_evaluations = 5;
  Recorder r{bowl, {}, {}};
  maximize(p, r.objective());
  ASSERT_FALSE(r.points.empty());
  EXPECT_NEAR(r.points[0][0], 1e4, 1e4 * 1e-12);
  EXPECT_NEAR(r.points[0][1], 100.0, 100.0 * 1e-12);
  EXPECT_NEAR(r.points[0][2], 5.0, 1e-12);
  // A local method starts at the start point (10^log10(start): exact to rounding).
  p.algorithm = "LN_BOBYQA";
  Recorder s{bowl, {}, {}};
  maximize(p, s.objective());
  ASSERT_FALSE(s.points.empty());
  for (size_t j = 0; j < p.variables.size(); ++j)
    EXPECT_NEAR(s.points[0][j], p.variables[j].start, std::abs(p.variables[j].start) * 1e-14);
}

TEST(NloptDriver, TheSameSeedGivesTheSameSequenceOfEvaluations) {
  for (const char* name : {"GN_CRS2_LM", "GN_ISRES", "GN_MLSL_LDS"}) {
    auto run = [&](unsigned long seed) {
      NloptProblem p = bowl_problem();
      p.algorithm = name;
      p.max_evaluations = 200;
      p.seed = seed;
      Recorder r{bowl, {}, {}};
      maximize(p, r.objective());
      return r.points;
    };
    const auto a = run(17), b = run(17), c = run(18);
    ASSERT_EQ(a.size(), b.size()) << name;
    ASSERT_EQ(a.size(), 200u) << name;
    bool identical = true;
    for (size_t k = 0; k < a.size(); ++k)
      for (size_t j = 0; j < a[k].size(); ++j)
        identical = identical && std::bit_cast<uint64_t>(a[k][j]) == std::bit_cast<uint64_t>(b[k][j]);
    EXPECT_TRUE(identical) << name << ": two runs with seed 17 evaluated different points";
    // MLSL_LDS draws its start points from a Sobol low-discrepancy sequence: no randomness to
    // seed. CRS2 and ISRES are random populations.
    if (std::string(name) != "GN_MLSL_LDS") {
      EXPECT_NE(a, c) << name << ": seeds 17 and 18 gave the same points (is the seed used?)";
    }
  }
}

TEST(NloptDriver, StopsAfterExactlyMaxEvaluations) {
  // 37 evaluations are far too few for the Rosenbrock valley: every algorithm runs the budget.
  for (const char* name : {"LN_BOBYQA", "LN_COBYLA", "LN_NELDERMEAD", "LN_SBPLX", "GN_DIRECT_L", "GN_CRS2_LM",
                           "GN_ISRES", "GN_MLSL_LDS"}) {
    NloptProblem p = rosenbrock_problem();
    p.algorithm = name;
    p.max_evaluations = 37;
    p.x_tolerance = 1e-12;
    Recorder r{rosenbrock, {}, {}};
    const NloptOutcome o = maximize(p, r.objective());
    EXPECT_EQ(r.points.size(), 37u) << name;
    EXPECT_EQ(o.evaluations, 37) << name;
    EXPECT_EQ(o.result, "MAXEVAL_REACHED") << name;
  }
}

TEST(NloptDriver, StopPredicateStopsEarlyAndKeepsTheBestSoFar) {
  NloptProblem p = bowl_problem();
  p.algorithm = "GN_CRS2_LM";
  p.max_evaluations = 500;
  Recorder r{bowl, {}, {}};
  int asked = 0;
  const NloptOutcome o = maximize(p, r.objective(), [&] { return ++asked >= 12; });
  ASSERT_EQ(r.points.size(), 12u);
  EXPECT_EQ(o.evaluations, 12);
  EXPECT_EQ(o.result, "interrupted");
  int argmax = 0;
  for (size_t k = 1; k < r.values.size(); ++k)
    if (r.values[k] > r.values[static_cast<size_t>(argmax)]) argmax = static_cast<int>(k);
  EXPECT_EQ(o.best_index, argmax);
  EXPECT_EQ(o.best_values, r.points[static_cast<size_t>(argmax)]);
  EXPECT_EQ(o.best_objective, r.values[static_cast<size_t>(argmax)]);
}

TEST(NloptDriver, BestIsTheFirstOfEqualObjectivesAndSkipsNonFiniteOnes) {
  // A flat objective: every evaluation ties, the first one is the best.
  NloptProblem p = bowl_problem();
  p.algorithm = "GN_CRS2_LM";
  p.max_evaluations = 20;
  NloptOutcome o = maximize(p, [](const std::vector<double>&) { return 1.0; });
  EXPECT_EQ(o.evaluations, 20);
  EXPECT_EQ(o.best_index, 0);
  // Infinite values never count as the best (NaN would make NLopt fail: the optimizer maps
  // failed designs to a finite score instead).
  int k = 0;
  std::vector<double> values;
  o = maximize(p, [&](const std::vector<double>& v) {
    const double f = (k++ % 3 == 0) ? HUGE_VAL : bowl(v);
    values.push_back(f);
    return f;
  });
  ASSERT_EQ(values.size(), 20u);
  ASSERT_GE(o.best_index, 0);
  EXPECT_NE(o.best_index % 3, 0);
  for (double f : values) {
    if (std::isfinite(f)) {
      EXPECT_LE(f, o.best_objective);
    }
  }
}

TEST(NloptDriver, UnknownAlgorithmIsRefusedWithTheValidNames) {
  NloptProblem p = bowl_problem();
  p.algorithm = "LN_BOBYQ";
  int calls = 0;
  try {
    maximize(p, [&](const std::vector<double>&) { return double(++calls); });
    FAIL() << "LN_BOBYQ was accepted";
  } catch (const NloptInputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("\"LN_BOBYQ\""), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean"), std::string::npos) << m;
    EXPECT_NE(m.find("valid: "), std::string::npos) << m;
    for (const char* name : {"LN_BOBYQA", "LN_COBYLA", "GN_DIRECT_L", "GN_ISRES", "GN_MLSL_LDS"})
      EXPECT_NE(m.find(name), std::string::npos) << name << " missing from: " << m;
  }
  EXPECT_EQ(calls, 0);
  // A gradient-based algorithm is not in the derivative-free list either.
  p.algorithm = "LD_LBFGS";
  EXPECT_THROW(maximize(p, bowl), NloptInputError);
  // The local method of MLSL is checked too.
  p.algorithm = "GN_MLSL_LDS";
  p.local_algorithm = "LN_NOPE";
  try {
    maximize(p, bowl);
    FAIL() << "local LN_NOPE was accepted";
  } catch (const NloptInputError& e) {
    EXPECT_NE(std::string(e.what()).find("local algorithm \"LN_NOPE\""), std::string::npos) << e.what();
  }
}

TEST(NloptDriver, BadProblemsAreRefusedBeforeTheSearch) {
  auto refused = [](NloptProblem p, const std::string& words) {
    int calls = 0;
    try {
      maximize(p, [&](const std::vector<double>&) { return double(++calls); });
      ADD_FAILURE() << "accepted, expected: " << words;
    } catch (const NloptInputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
    EXPECT_EQ(calls, 0);
  };
  NloptProblem p = bowl_problem();
  p.variables[2].low = 11.0;  // > high
  refused(p, "variable 2: bounds must be finite with low < high");
  p = bowl_problem();
  p.variables[0].low = 0.0;
  refused(p, "variable 0: a log scale needs low > 0");
  p = bowl_problem();
  p.variables[1].start = 2e3;
  refused(p, "variable 1: start lies outside [low, high]");
  p = bowl_problem();
  p.max_evaluations = 0;
  refused(p, "max_evaluations must be >= 1");
  p = bowl_problem();
  p.variables.clear();
  refused(p, "no variables");
}

TEST(NloptDriver, AnExceptionOfTheObjectiveEndsTheSearchAndComesOut) {
  NloptProblem p = bowl_problem();
  p.algorithm = "LN_SBPLX";
  int calls = 0;
  try {
    maximize(p, [&](const std::vector<double>& v) {
      if (++calls == 4) throw std::runtime_error("design 4 failed");
      return bowl(v);
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "design 4 failed");
  }
  EXPECT_EQ(calls, 4);
}

}  // namespace
}  // namespace buckle::study
