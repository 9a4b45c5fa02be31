#include "engine/simulate/load_ramp.h"

#include <cmath>

#include "engine/model/invalid_parameter.h"

namespace buckle::simulate {

void LoadRamp::validate() const {
  for (auto [key, x] : {std::pair{"load.start_N", start_N}, std::pair{"load.end_N", end_N},
                        std::pair{"load.ramp_rate_N_per_s", ramp_rate_N_per_s}})
    if (!std::isfinite(x)) throw InvalidParameter(key, format_value(x), "must be finite");
  if (start_N < 0.0)
    throw InvalidParameter("load.start_N", format_value(start_N), "must be >= 0 (compression)");
  if (end_N <= start_N)
    throw InvalidParameter("load.end_N", format_value(end_N),
                           "must be greater than start_N = " + format_value(start_N));
  if (ramp_rate_N_per_s <= 0.0)
    throw InvalidParameter("load.ramp_rate_N_per_s", format_value(ramp_rate_N_per_s), "must be > 0");
}

}  // namespace buckle::simulate
