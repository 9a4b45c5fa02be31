#include "engine/simulate/simulation_parameters.h"

#include <cmath>
#include <string>

#include "engine/model/invalid_parameter.h"

namespace buckle::simulate {

void SimulationParameters::validate() const {
  if (!std::isfinite(load_segment_N) || load_segment_N < 0)
    throw InvalidParameter("simulation.load_segment_N", format_value(load_segment_N),
                           "must be > 0, or 0 (automatic)");
  if (decimation < 1)
    throw InvalidParameter("simulation.decimation", std::to_string(decimation), "must be >= 1");
  if (!std::isfinite(family_tolerance) || family_tolerance <= 0 || family_tolerance > 1e-3)
    throw InvalidParameter("simulation.family_tolerance", format_value(family_tolerance),
                           "must be in (0, 1e-3]");
}

}  // namespace buckle::simulate
