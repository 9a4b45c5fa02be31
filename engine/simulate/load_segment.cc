#include "engine/simulate/load_segment.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/model/modal_analysis.h"

namespace buckle::simulate {

double first_mode_frequency_Hz(const model::StructuralModel& structure) {
  double omega = 0;
  for (int p = 0; p < (structure.planes_identical ? 1 : 2); ++p)
    omega = std::max(omega, model::plane_modes(structure.planes[p], 1).omega_rad_per_s(0));
  return omega / (2 * std::numbers::pi);
}

double segment_load_N(const SimulationParameters& simulation, double rate, double first_mode_Hz) {
  if (simulation.load_segment_N > 0) return simulation.load_segment_N;
  return std::min(kLargestAutomaticSegment_N, rate / first_mode_Hz);
}

long long blocks_per_segment(double segment_load, double block_load) {
  return std::max<long long>(1, std::llround(segment_load / block_load));
}

}  // namespace buckle::simulate
