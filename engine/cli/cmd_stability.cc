// buckle stability [STUDY] [--json] [--threads N]: closed-loop stability boundary F_max_eigen at frozen loads.

#include <omp.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <vector>
#include <string>

#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/cli/study_arguments.h"
#include "engine/evaluation/command_reports.h"
#include "engine/simulate/loop_margins.h"
#include "engine/study/study_parser.h"

namespace buckle::cli {
namespace {

struct StabilityOptions {
  StudyArguments study;
  bool json = false;
  bool no_timing = false;
  bool continuous = false;
  bool no_margins = false;
  double scan_step_N = 500.0;
  double tolerance_N = 0.5;
  int threads = 0;  // 0: all cores
};

std::string interval_text(double lo, double hi) {
  char t[64];
  std::snprintf(t, sizeof t, "[%.3f, %s]", lo, std::isfinite(hi) ? std::to_string(hi).substr(0, 5).c_str() : "> 10");
  return t;
}

std::string poles_zeros_text(const std::vector<std::complex<double>>& v, double below) {
  std::string t;
  for (const auto& z : v) {
    if (!(std::abs(z) < below)) continue;
    char one[64];
    if (z.imag() == 0)
      std::snprintf(one, sizeof one, "%s%.1f", t.empty() ? "" : ", ", z.real());
    else
      std::snprintf(one, sizeof one, "%s%.1f%+.1fi", t.empty() ? "" : ", ", z.real(), z.imag());
    t += one;
  }
  return t.empty() ? "none" : t;
}

// The margins' table (command_reports.h, stability_json has the same numbers).
void print_margins(const study::StabilityReport& r) {
  const double listed = 2 * std::numbers::pi * r.sample_rate_Hz;
  const double tau = simulate::loop_delay_s(r.delay_samples, 1.0 / r.sample_rate_Hz);
  for (const simulate::LoadMargins& m : r.margins) {
    std::printf("  margins at %.1f N = %.2f F_max_eigen = %.3f F_cr (sampled loop; floor tau = %.3g ms):\n", m.load_N,
                r.boundary.F_max_eigen_N > 0 ? m.load_N / r.boundary.F_max_eigen_N : 1.0, m.load_N / r.F_cr_N, 1e3 * tau);
    for (const simulate::PlaneMargins& p : m.planes) {
      const char* plane = p.plane == 0 ? "y" : "z";
      for (const simulate::ChannelPolesZeros& c : p.channels)
        std::printf("    plane %s %-13s RHP poles [1/s] %s; RHP zeros below 2 pi f_s [1/s] %s; floor %.3f\n", plane,
                    simulate::to_string(c.channel), poles_zeros_text(c.rhp_poles, INFINITY).c_str(),
                    poles_zeros_text(c.rhp_zeros, listed).c_str(), simulate::sensitivity_floor(c, tau));
      std::printf("    plane %s ||S_i|| peak %.3f at %.1f Hz (floor %.3f); gain margin %s; extra delay %s samples;\n",
                  plane, p.peak.peak, p.peak.frequency_Hz, p.sensitivity_floor,
                  interval_text(p.gain.lo, p.gain.hi).c_str(),
                  std::isfinite(p.extra_delay_samples) ? std::to_string(p.extra_delay_samples).substr(0, 5).c_str() : "> 4");
      if (p.higher.mode > 0)
        std::printf("            closest higher mode %d at %.1f Hz, |z| = %.6f (1 - |z| = %.2e)\n", p.higher.mode,
                    p.higher.frequency_Hz, p.higher.modulus, p.higher.distance);
    }
  }
  const study::RobustMargins& rm = r.robust;
  if (rm.boundary)
    std::printf("  F_max_robust         %8.1f N = %.3f F_cr   (%s%s%s)\n", rm.boundary->F_max_robust_N,
                rm.boundary->F_max_robust_N / r.F_cr_N, simulate::to_string(rm.boundary->status),
                rm.boundary->failed.empty() ? "" : "; above it fails: ", rm.boundary->failed.c_str());
  if (rm.ceiling)
    std::printf("  robust_ceiling       %8.1f N = %.3f F_cr   (floor reaches sensitivity_peak %.3g; %s)\n", rm.ceiling->F_N,
                rm.ceiling->F_N / r.F_cr_N, r.required.sensitivity_peak, simulate::to_string(rm.ceiling->status));
}

int run_stability(const StabilityOptions& o) {
  const study::StudyDefinition s =
      load_study(o.study);
  return study::with_study_positions(s, [&] {
    study::StabilityRequest request;
    request.scan_step_N = o.scan_step_N;
    request.tolerance_N = o.tolerance_N;
    request.threads = o.threads > 0 ? o.threads : omp_get_num_procs();
    request.continuous = o.continuous;
    request.margins = !o.no_margins;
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
    print_margins(report);
    return int{kSuccess};
  });
}

}  // namespace

Handler add_stability_command(CLI::App& app) {
  auto o = std::make_shared<StabilityOptions>();
  CLI::App* cmd = app.add_subcommand(
      "stability",
      "Closed-loop stability boundary: the lowest frozen load at which the sampled closed loop\n"
      "(truth plant + controller) is unstable, and the mode that goes unstable; then the loop's\n"
      "margins there and at 0.9 of it (RHP poles and zeros, sensitivity floor and peak, gain\n"
      "margin, extra delay, closest higher mode) and, with [evaluate.margins], F_max_robust.\n"
      "Example: buckle stability studies/paper_baseline.toml --json\n"
      "Example: buckle stability studies/paper_baseline.toml --set evaluate.margins.sensitivity_peak=4");
  add_study_arguments(cmd, o->study, false, "study file (TOML)");
  cmd->add_flag("--json", o->json, "print JSON instead of a table");
  cmd->add_flag("--no-timing", o->no_timing, kNoTimingHelp);
  cmd->add_flag("--continuous", o->continuous, "analyse the continuous-time loop instead of the sampled one");
  cmd->add_flag("--no-margins", o->no_margins,
                "leave out the margins at F_max_eigen and 0.9 F_max_eigen and [evaluate.margins]'s F_max_robust");
  cmd->add_option("--scan-step", o->scan_step_N, "load step of the bracketing scan [N]")->check(CLI::PositiveNumber);
  cmd->add_option("--tolerance", o->tolerance_N, "width of the final bracket of the boundary [N]")->check(CLI::PositiveNumber);
  cmd->add_option("--threads", o->threads, "threads for the scan's spectra (default: all cores; same result)")
      ->check(CLI::Range(1, 1024));
  return [o] { return run_stability(*o); };
}

}  // namespace buckle::cli
