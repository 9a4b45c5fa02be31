#pragma once
// The LQR kinds' controller law (Fig. 3) as a linear system per plane (linear_controller.h):
// modal filter and LQR gain folded into the strain-space gain G = K blkdiag(T, T, T)
// (gain_schedule.h), a first-order Butterworth high-pass differentiator and an integrator per
// gauge, and the optional command low-pass per support (measurement.h), at the sample rate
// (Tustin sections) or in the continuous analysis form.
//
// Per plane p, three blocks in series (linear_controller.h), with the sections (a, b, c, d) of
// measurement.h (differentiator _d, integrator _i, low-pass _l) and G's plane blocks G_y, G_d,
// G_i (rows u_A, u_B = inputs p, p + 2; columns gauges p, p + 2 of each group):
//   1. gauge filters, y -> z = [y; c_d w + d_d y; c_i s + d_i y],  w+ = a_d w + b_d y,  s+ = a_i s + b_i y
//      states [w_1, w_2 | s_1, s_2]; the integral channel and s only for integral_lqr
//   2. gain, z -> u_c = -[G_y G_d G_i] z, no states
//   3. command low-pass (if command_lowpass_Hz > 0), u = c_l l + d_l u_c,  l+ = a_l l + b_l u_c,
//      states [l_A, l_B]
// so the composed state order per plane is [w_1, w_2 | s_1, s_2 | l_A, l_B]. w and s are the
// sections' states (input scaling b = 1 in discrete time, so strain [-]; in the continuous form
// w [-] and s = integral of strain [s]); l is in N. Start state: the differentiator at its
// steady state for a constant strain, integrators and low-pass at rest. Stepped block by block,
// the law does per sample what the chain of Fig. 3 does channel by channel, in the same order.
//
// G must not couple the planes (the CARE is solved plane by plane and its gain is exactly
// block-diagonal, plane_care.h); a cross-plane entry is refused with DesignFailure rather than
// dropped.

#include "engine/control/controller_parameters.h"
#include "engine/control/integral_lqr.h"
#include "engine/control/linear_controller.h"
#include "engine/control/schedule_point.h"

namespace buckle::control {

// The LQR kinds' design at point.load_N on point.reduced (controller_kinds.h): modal filter
// (refused as DesignFailure where C_0 Phi is singular), CARE (eq. 24; a failure is a
// DesignFailure), strain-space gain, and both laws.
void design_lqr_point(SchedulePoint& point, const DesignPlant& plant, const ControllerParameters& parameters);

// The law of strain-space gain G [4 x 12] (u = -G [y; dy/dt; integral y]) at load F.
LinearController lqr_controller(const Gain& G, const ControllerParameters& parameters, TimeDomain domain,
                                double load_N);

}  // namespace buckle::control
