#include "engine/study/optimize_definition.h"

#include <nlopt.h>

namespace buckle::study {

std::vector<std::string> derivative_free_algorithms() {
  std::vector<std::string> out;
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    const std::string name = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
    if (name.rfind("LN_", 0) == 0 || name.rfind("GN_", 0) == 0) out.push_back(name);
  }
  return out;
}

}  // namespace buckle::study
