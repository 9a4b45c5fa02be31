#pragma once
// The one matrix-compare helper of the test suite (docs/ARCHITECTURE.md#tests): prints both
// matrices on failure.

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <string>

namespace buckle::test {

// max |a - b| <= abs_tol + rel_tol * max|b|, with both matrices printed otherwise.
::testing::AssertionResult matrices_near(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected,
                                         double rel_tol, double abs_tol = 0.0);

// Relative difference |a - b| / |b| for scalars, for messages.
double relative_difference(double actual, double expected);

// min(|a - b|, |a + b|) / |b|: the distance of two vectors up to sign (eigenvectors), relative to
// the second.
double distance_up_to_sign(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

}  // namespace buckle::test

#define EXPECT_MATRIX_NEAR(a, b, rel, abs) EXPECT_TRUE(::buckle::test::matrices_near((a), (b), (rel), (abs)))
