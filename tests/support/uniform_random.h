#pragma once
// Uniform numbers in [-1, 1) from std::mt19937_64, whose output sequence the C++ standard fixes
// (unlike std::uniform_real_distribution's), so the tests' "random" matrices are the same
// everywhere.

#include <Eigen/Dense>
#include <cstdint>
#include <random>

namespace buckle::test {

class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  double next() { return static_cast<double>(engine_() >> 11) * 0x1.0p-52 - 1.0; }
  Eigen::MatrixXd matrix(Eigen::Index rows, Eigen::Index cols) {
    Eigen::MatrixXd X(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < cols; ++j) X(i, j) = next();
    return X;
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace buckle::test
