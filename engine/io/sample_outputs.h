#pragma once
// The per-sample outputs, declared once: visit_sample_outputs() lists every output of a sample
// with its /samples dataset name (SI unit in the name), units, kind (number | integer | choice),
// description and whether /summary describes it. The results file (write_row, read_row,
// read_block; merge goes through them), check-results (through the schema), /summary, the MPI
// wire format (parallel/mpi_wire.cc), the row conversion (evaluation/sample_row.cc), `buckle simulate
// --json` and the CSV export (csv_export.h) all walk this list. The schema results_schema/results.v2.json stays hand-written for
// its readers; tests/io/sample_outputs_test.cc requires it to hold exactly these outputs.
//
// How to add a per-sample output:
//  1. a field in SampleOutputs (default = the dataset's fill: kNotEvaluated, 0 or "") and its
//     line in visit_sample_outputs (Summary::statistics and a Spearman dataset name if /summary
//     describes it; numbers only);
//  2. its objects in results_schema/results.v2.json (the test SampleOutputs.ListAndSchemaAgree
//     prints the missing ones as JSON lines to paste);
//  3. its value in study::evaluate_sample (engine/evaluation/sample_evaluation.cc).
// An output added to the current layout version is `added_later` (files written before it
// lack its dataset) and "optional" in the schema.
//
// Visitors implement, for each kind (the value is T& or const T& as the outputs are):
//   v.number(info, double&)                        float64 dataset with units info.unit
//   v.integer(info, int&)                          int32 dataset, no units
//   v.choice(info, std::string&, ChoiceValues)     fixed-length string32 enum (kEnumLength
//                                                  bytes), no units; the allowed values

#include <cstddef>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace buckle::io {

inline constexpr double kNotEvaluated = std::numeric_limits<double>::quiet_NaN();

// Whether /summary describes an output: statistics = the group /summary/<name> (count, mean,
// std, min, max, quantiles over the ok rows with a finite value, summary.h) and the Spearman
// correlation of each parameter with it in /summary/<spearman> (the rows it is over in
// <spearman>_n, its 95 % interval in <spearman>_ci).
enum class Summary { none, statistics };

// Whether a completed row with status "ok" must hold a finite value of a number output (the
// schema's "finite_if_ok": the root's evaluate values under which it must; check-results
// reports a NaN or infinity there): no (NaN allowed), ramp (whenever the load ramp was
// evaluated: evaluate = ramp | both), always (ramp | eigen | both).
enum class FiniteIfOk { no, ramp, always };

struct OutputInfo {
  std::string_view name;         // the dataset /samples/<name>
  std::string_view unit;         // number: its units attribute (CF style, "1" dimensionless); else ""
  std::string_view description;  // its description attribute
  Summary summary = Summary::none;
  std::string_view spearman = {};  // Summary::statistics: the dataset /summary/<spearman>, beside
                                   // it /summary/<spearman>_n and /summary/<spearman>_ci
  FiniteIfOk finite_if_ok = FiniteIfOk::no;
  // An output added after the layout version was fixed (the schema's "optional": true): a file
  // written before it existed lacks its dataset; such a file reads it as its fill and, resumed,
  // goes on without it (results_file.cc).
  bool added_later = false;
};

using ChoiceValues = std::initializer_list<std::string_view>;

// The outputs of one sample; NaN (kNotEvaluated) = not evaluated. io::SampleRow and
// study::SampleOutcome are a SampleOutputs plus their own bookkeeping.
struct SampleOutputs {
  double F_max_N = kNotEvaluated;
  double F_max_over_F_cr = kNotEvaluated;
  double F_max_eigen_N = kNotEvaluated;
  double F_adm_passive_N = kNotEvaluated;
  double F_cr_N = kNotEvaluated;
  double F_cr_reduced_N = kNotEvaluated;
  double peak_stack_force_N = kNotEvaluated;
  double peak_stroke_m = kNotEvaluated;
  std::string ramp_outcome;     // held | deflection_limit_reached | stroke_limit_reached | failed_nonfinite | ""
  std::string eigen_outcome;    // found | stable_to_end | unstable_at_start | ""
  double unstable_frequency_Hz = kNotEvaluated;
  double unstable_growth_rate_per_s = kNotEvaluated;
  int unstable_mode = 0;        // 1-based structural mode, 0 if none
  double F_max_robust_N = kNotEvaluated;   // [evaluate.margins] set
  double robust_ceiling_N = kNotEvaluated;  // [evaluate.margins] sensitivity_peak set
  double wall_time_s = kNotEvaluated;
};

// The list. Outputs: SampleOutputs or a type derived from it, const or not.
template <class Outputs, class V>
void visit_sample_outputs(Outputs& o, V&& v) {
  v.number({"F_max_N", "N",
            "largest axial load of the ramp at which the controlled beam still held (ramp evaluation)",
            Summary::statistics, "spearman_F_max", FiniteIfOk::ramp},
           o.F_max_N);
  v.number({"F_max_over_F_cr", "1", "F_max_N divided by the sample's F_cr_N", Summary::none, {}, FiniteIfOk::ramp},
           o.F_max_over_F_cr);
  v.number({"F_max_eigen_N", "N", "closed-loop stability boundary from eigenvalues (eigen evaluation)",
            Summary::statistics, "spearman_F_max_eigen"},
           o.F_max_eigen_N);
  v.number({"F_adm_passive_N", "N",
            "load at which the passive (uncontrolled) beam reached the admissible deflection on the same ramp"},
           o.F_adm_passive_N);
  v.number({"F_cr_N", "N", "ideal buckling load of the sample's truth model", Summary::none, {}, FiniteIfOk::always},
           o.F_cr_N);
  v.number({"F_cr_reduced_N", "N", "critical load of the sample's reduced design model"}, o.F_cr_reduced_N);
  v.number({"peak_stack_force_N", "N",
            "largest piezo stack force the controller commanded on the ramp (after the stack force limit), "
            "over both supports and every sample up to F_max_N (0 without a controller)",
            Summary::none, {}, FiniteIfOk::no, true},
           o.peak_stack_force_N);
  v.number({"peak_stroke_m", "m",
            "largest piezo stack stroke (elongation along the stack) on the ramp, over both supports and "
            "every sample up to F_max_N (NaN unless simulation.track_stroke or a stroke limit)",
            Summary::none, {}, FiniteIfOk::no, true},
           o.peak_stroke_m);
  v.choice({"ramp_outcome", "",
            "how the controlled ramp ended: held to the end of the load range, reached the admissible "
            "deflection (the normal end: F_max_N is the load at that moment), a stack reached its stroke "
            "limit (controller.actuator.stroke_limit_m), non-finite state; '' if not simulated"},
           o.ramp_outcome, {"held", "deflection_limit_reached", "stroke_limit_reached", "failed_nonfinite", ""});
  v.choice({"eigen_outcome", "",
            "stability boundary search: boundary found, stable over the whole load range, unstable already "
            "at the start; '' if not evaluated"},
           o.eigen_outcome, {"found", "stable_to_end", "unstable_at_start", ""});
  v.number({"unstable_frequency_Hz", "Hz",
            "frequency of the closed-loop pole that crosses into the right half plane at F_max_eigen_N (0 for "
            "a real pole)"},
           o.unstable_frequency_Hz);
  v.number({"unstable_growth_rate_per_s", "1/s", "real part of that pole just beyond the boundary"},
           o.unstable_growth_rate_per_s);
  v.integer({"unstable_mode", "", "1-based structural mode the unstable pole belongs to (0 if none or unknown)"},
            o.unstable_mode);
  v.number({"F_max_robust_N", "N",
            "largest frozen load up to which the loop is stable and meets the margins of [evaluate.margins] "
            "(NaN where none are set)",
            Summary::none, {}, FiniteIfOk::no, true},
           o.F_max_robust_N);
  v.number({"robust_ceiling_N", "N",
            "load at which the sensitivity floor of the plant's RHP poles and zeros alone reaches "
            "evaluate.margins.sensitivity_peak: no controller with this gauge and actuator placement meets it above "
            "(NaN where no peak is set)",
            Summary::none, {}, FiniteIfOk::no, true},
           o.robust_ceiling_N);
  v.number({"wall_time_s", "s", "wall-clock time spent evaluating the sample"}, o.wall_time_s);
}

// The list as data, in visiting order (for code that needs it without a row).
enum class OutputKind { number, integer, choice };
struct OutputDeclaration {
  OutputInfo info;
  OutputKind kind = OutputKind::number;
  std::vector<std::string_view> choices;  // choice: the allowed values
};
const std::vector<OutputDeclaration>& sample_output_list();

// Names of the outputs with Summary::statistics, in list order: the quantities of /summary
// (SummaryData::quantities) and the columns of a RowBlock.
const std::vector<std::string>& summarised_outputs();
// Position of `name` in summarised_outputs(); throws std::out_of_range if it is not summarised.
std::size_t summarised_position(std::string_view name);

// The outputs as a JSON object keyed by dataset name (NaN -> null), for the CLI.
nlohmann::json sample_outputs_json(const SampleOutputs& outputs);

}  // namespace buckle::io
