// buckle stability [STUDY] [--json] [--threads N]: closed-loop stability boundary F_max_eigen at frozen loads.

#include <omp.h>

#include <cstdio>
#include <string>

#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/cli/study_arguments.h"
#include "engine/evaluation/command_reports.h"
#include "engine/study/study_parser.h"

namespace buckle::cli {
namespace {

struct StabilityOptions {
  StudyArguments study;
  bool json = false;
  bool no_timing = false;
  bool continuous = false;
  double scan_step_N = 500.0;
  double tolerance_N = 0.5;
  int threads = 0;  // 0: all cores
};

int run_stability(const StabilityOptions& o) {
  const study::StudyDefinition s =
      load_study(o.study);
  return study::with_study_positions(s, [&] {
    study::StabilityRequest request;
    request.scan_step_N = o.scan_step_N;
    request.tolerance_N = o.tolerance_N;
    request.threads = o.threads > 0 ? o.threads : omp_get_num_procs();
    request.continuous = o.continuous;
    const study::StabilityReport report = study::stability_report(s, request);
    const simulate::StabilityBoundary& b = report.boundary;
    const double F_cr = report.F_cr_N;
    if (o.json) {
      print_json(study::stability_json(report), !o.no_timing);
      return int{kSuccess};
    }
    std::printf("buckle stability: %s (%s time)\n", s.study.name.c_str(), o.continuous ? "continuous" : "discrete");
    std::printf("  F_cr                 %8.1f N\n", F_cr);
    std::printf("  F_max_eigen          %8.1f N = %.3f F_cr   (%s)\n", b.F_max_eigen_N, b.F_max_eigen_N / F_cr,
                simulate::to_string(b.status));
    if (b.status != simulate::BoundaryStatus::stable_to_end)
      std::printf("  unstable at %.1f N:  %s (%.0f %% of the eigenvector), %.1f Hz, growth %.2f 1/s, plane %s\n",
                  b.mode.load_N, b.mode.kind().c_str(), 100 * b.mode.structural_fraction, b.mode.frequency_Hz,
                  b.mode.growth_rate_per_s, b.mode.plane == 0 ? "y" : "z");
    std::printf("  %d evaluations, %.3f s\n", b.evaluations, b.wall_time_s);
    return int{kSuccess};
  });
}

}  // namespace

Handler add_stability_command(CLI::App& app) {
  auto o = std::make_shared<StabilityOptions>();
  CLI::App* cmd = app.add_subcommand(
      "stability",
      "Closed-loop stability boundary: the lowest frozen load at which the sampled closed loop\n"
      "(truth plant + controller) is unstable, and the mode that goes unstable.\n"
      "Example: buckle stability studies/paper_baseline.toml --json");
  add_study_arguments(cmd, o->study, false, "study file (TOML)");
  cmd->add_flag("--json", o->json, "print JSON instead of a table");
  cmd->add_flag("--no-timing", o->no_timing, kNoTimingHelp);
  cmd->add_flag("--continuous", o->continuous, "analyse the continuous-time loop instead of the sampled one");
  cmd->add_option("--scan-step", o->scan_step_N, "load step of the bracketing scan [N]")->check(CLI::PositiveNumber);
  cmd->add_option("--tolerance", o->tolerance_N, "width of the final bracket of the boundary [N]")->check(CLI::PositiveNumber);
  cmd->add_option("--threads", o->threads, "threads for the scan's spectra (default: all cores; same result)")
      ->check(CLI::Range(1, 1024));
  return [o] { return run_stability(*o); };
}

}  // namespace buckle::cli
