#pragma once
// A double as a JSON value: the number, or null where it is not finite (NaN = not evaluated,
// infinities), as every JSON object of buckle writes numbers.

#include <cmath>
#include <nlohmann/json.hpp>

namespace buckle::io {

inline nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

}  // namespace buckle::io
