#pragma once
// A computation that cannot be carried out for its inputs: a matrix that is not positive
// definite, an eigensolver that does not converge, a matrix exponential out of range. It is a
// property of the study's numbers, not a defect of the program: the CLI reports it as bad
// input (exit code 2, cli/cli_common.h), and a sample that meets one is recorded as failed
// with this message (evaluation/sample_evaluation.h).

#include <stdexcept>

namespace buckle::numerics {

class NumericalFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace buckle::numerics
