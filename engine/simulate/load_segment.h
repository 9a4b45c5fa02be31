#pragma once
// The ramp's load segments (closed_loop.h): the plant's load is frozen per segment, at the
// segment's midpoint load, so that one set of exact maps serves every block of the segment. A
// segment is a whole number of S-sample blocks, at least one.
//
// The error of a frozen load: the plant sees a staircase instead of the ramp, i.e. the ramp plus
// a sawtooth of amplitude dF / 2 and period T_seg = dF / rate (dF the segment's load). Measured
// on the paper case (passive, F at 0.5 mm midspan deflection against the static 2859.80 N):
//   - T_seg long against the first bending mode's period: the beam follows every step of the
//     staircase, and with the first mode damped at 1.5 % it overshoots each step by nearly the
//     step itself, so F at 0.5 mm comes out up to ~dF low: at 10 N/s with fixed 5 N segments
//     (0.5 s) 2855.05 N (-0.17 %); 1 N (0.1 s) 2859.05 N; 0.5 N 2859.54 N; 0.3 N (30 ms)
//     2859.35 N; 0.2 N (20 ms) 2859.65 N; 0.1 N (10 ms) 2859.77 N; at 100 N/s, 5 N (50 ms)
//     2855.50 N.
//   - T_seg at most one period of the first mode: the sawtooth's frequency lies at or above the
//     first mode (whose frequency a compressive load only lowers), the beam averages it, and
//     the segment's error stays below 0.05 N at every rate up to 1000 N/s: 10 N/s, 5 ms:
//     2859.797 N against 2859.798 N with 1 ms segments; 100 N/s 2859.807 against 2859.819 N;
//     1000 N/s 2860.097 against 2860.049 N (the rest of the 0.3 N above the static value is the
//     beam's real dynamic lag behind a ramp of 1000 N/s).
// (buckle simulate studies/paper_baseline.toml --set controller.kind=none
//  --set load.ramp_rate_N_per_s=R --set simulation.load_segment_N=dF; at 1000 N/s 1 N blocks,
//  at 10 N/s 0.01 N blocks.)
// Hence the automatic segment (simulation.load_segment_N = 0, the default):
//   dF = min(5 N, rate / f_1)
// with f_1 the structure's first natural frequency at zero load, the higher of the two planes'
// (the first mode's shortest period over every compressive load): a segment lasts at most one
// period of the first mode, and never spans more than 5 N (at ramps faster than 5 N * f_1,
// ~1000 N/s for the paper model, the 5 N bound decides; 1 N instead moves the paper case's
// passive F by 0.05 N at 1000 N/s). For the paper model f_1 = 200.4 Hz, so the 1000 N/s default
// ramp keeps its 5 N segments (4.99 N, five 1 N blocks), and a 10 N/s ramp gets 0.05 N ones.
// The cost: each segment interpolates the lifted maps once (plant_family.h), so a slow ramp now
// costs per sample what the 1000 N/s ramp does (`buckle simulate` of the passive 10 N/s ramp
// to 0.5 mm, 2.86e6 samples: 5.3 s against 3.3-3.5 s with 5 N segments, side by side on a
// loaded machine).
// A positive load_segment_N fixes dF (rounded to whole blocks) whatever the rate: an explicit
// override, e.g. for a convergence check (halve it).
//
// Why not the load varying within a segment instead (the maps linearised in F between the
// segment's ends, blended per block): every block would then form its own maps (a pass over two
// maps of 29,000 entries, 2/9 of the family's interpolation, which at the default 1000 N/s is
// shared by five blocks) or apply two maps to the state (the lifted products, ~37 % of the
// loop, twice); either makes the 1000 N/s ramp dearer, while blocks of a 5 ms segment already
// give 0.0001 % at 10 N/s. Measured for scale: 1 N segments at 1000 N/s (one interpolation per
// block) made `buckle simulate` of the paper case (both ramps) 0.07-0.12 s slower than 5 N ones
// (0.16-0.25 s, three runs each, on a loaded machine).

#include "engine/model/structural_model.h"
#include "engine/simulate/simulation_parameters.h"

namespace buckle::simulate {

// The largest load of an automatic segment [N].
inline constexpr double kLargestAutomaticSegment_N = 5.0;

// f_1 [Hz]: the higher of the two planes' lowest natural frequencies at zero axial load.
double first_mode_frequency_Hz(const model::StructuralModel& structure);

// The segment's load dF [N] before it is rounded to whole blocks: load_segment_N if positive,
// else min(kLargestAutomaticSegment_N, rate / f_1).
double segment_load_N(const SimulationParameters& simulation, double ramp_rate_N_per_s, double first_mode_Hz);

// Blocks per segment: round(dF / block_load) >= 1, block_load = rate T S.
long long blocks_per_segment(double segment_load_N, double block_load_N);

}  // namespace buckle::simulate
