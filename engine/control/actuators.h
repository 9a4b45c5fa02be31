#pragma once
// Piezo stack actuators of the piezo-elastic supports (paper §2.1): three stacks per support
// at 120 degrees in the y-z plane, stack i pushing along e_i = (cos a_i, sin a_i) with
// a_i = a_1 + (i - 1) 120 degrees. The support force is F = sum_i f_i e_i.
//
// Distribution (F -> stack forces): of all f with E f = F (E = [e_1 e_2 e_3], 2 x 3) the one of
// least peak force max|f_i|: the minimum-norm solution (2/3) E^T F shifted along the common
// mode (1, 1, 1), which exerts no net force (sum e_i = 0), to centre its extremes. With a
// per-stack limit L the reachable support forces form the hexagon E [-L, L]^3 (circumradius 2L
// towards +-e_i, inradius sqrt(3) L between them), so under saturation the angle matters.
//
// Saturation keeps the direction of the demanded force: if the peak stack force exceeds L, the
// demand is scaled by L / peak (the peak is positively homogeneous in F), which puts it on the
// hexagon boundary in the same direction.
//
// Units: forces N, angles degrees.

#include <Eigen/Dense>

namespace buckle::control {

// The stack directions E = [e_1 e_2 e_3] (2 x 3); the overloads taking E let a loop that
// distributes forces every sample compute it once.
using StackDirections = Eigen::Matrix<double, 2, 3>;
StackDirections stack_directions(double first_stack_angle_deg);

Eigen::Vector3d stack_forces(const Eigen::Vector2d& support_force, double first_stack_angle_deg);
Eigen::Vector3d stack_forces(const Eigen::Vector2d& support_force, const StackDirections& E);
Eigen::Vector2d support_force(const Eigen::Vector3d& stack_forces, double first_stack_angle_deg);

// The stacks' elongations e_i . r for a displacement r = (v, w) of the extension end they push [m]
// (a stack between the fixed support frame and the extension end; positive = extended).
Eigen::Vector3d stack_strokes(const Eigen::Vector2d& displacement_m, double first_stack_angle_deg);
Eigen::Vector3d stack_strokes(const Eigen::Vector2d& displacement_m, const StackDirections& E);

// The demanded support force limited to what stacks of limit L can deliver, same direction.
// limit <= 0 means unlimited.
Eigen::Vector2d saturate_support_force(const Eigen::Vector2d& demand, double stack_limit_N,
                                       double first_stack_angle_deg);

}  // namespace buckle::control
