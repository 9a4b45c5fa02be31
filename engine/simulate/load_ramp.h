#pragma once
// The axial load history F_x(t) of the ramp simulation (paper §4.2: a slow ramp 0 - 3400 N that
// represents quasi-static loading): F_x(t) = start + rate * t for 0 <= t <= (end - start) / rate.

#include "engine/model/field_visitor.h"

namespace buckle::simulate {

struct LoadRamp {
  double start_N = 0.0;
  double end_N = 5000.0;
  double ramp_rate_N_per_s = 1000.0;

  double duration_s() const { return (end_N - start_N) / ramp_rate_N_per_s; }
  double load_at(double t_s) const { return start_N + ramp_rate_N_per_s * t_s; }

  // InvalidParameter unless 0 <= start < end and rate > 0, all finite.
  void validate() const;

  template <class Visitor>
  void visit(Visitor& v) {
    v.number("start_N", start_N, "N", "axial load at t = 0");
    v.number("end_N", end_N, "N", "axial load at the end of the ramp");
    v.number("ramp_rate_N_per_s", ramp_rate_N_per_s, "N/s", "loading rate dF_x/dt");
  }
};

}  // namespace buckle::simulate
