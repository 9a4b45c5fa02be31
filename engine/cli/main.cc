// buckle: one CLI for active buckling control studies (Schaeffner & Platz 2016).

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>

#include "buckle_version.h"
#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/io/hdf5_access.h"
#include "engine/parallel/heap_policy.h"
#include "engine/parallel/mpi_session.h"

namespace {

int run_main(int argc, char** argv) {
  CLI::App app{
      "buckle - parametric studies of active buckling control of an imperfect beam-column\n"
      "with piezo-elastic supports and integral LQR control (Schaeffner & Platz 2016).\n\n"
      "Examples:\n"
      "  buckle model --json                       paper defaults: F_cr, frequencies, F_adm\n"
      "  buckle model studies/paper_baseline.toml  the same for a study file\n",
      "buckle"};
  app.set_version_flag("--version", std::string("buckle ") + BUCKLE_VERSION + " (" +
                                        BUCKLE_GIT_COMMIT + ")");
  app.require_subcommand(1);
  app.fallthrough(false);
  std::map<const CLI::App*, buckle::cli::Handler> handlers;
  auto add = [&](buckle::cli::Handler (*adder)(CLI::App&)) {
    const size_t before = app.get_subcommands({}).size();
    buckle::cli::Handler h = adder(app);
    handlers[app.get_subcommands({})[before]] = std::move(h);
  };
  add(&buckle::cli::add_model_command);
  add(&buckle::cli::add_simulate_command);
  add(&buckle::cli::add_design_command);
  add(&buckle::cli::add_stability_command);
  add(&buckle::cli::add_run_command);
  add(&buckle::cli::add_optimize_command);
  add(&buckle::cli::add_check_results_command);
  add(&buckle::cli::add_merge_command);
  add(&buckle::cli::add_show_command);
  add(&buckle::cli::add_export_command);
  bool json = false;
  for (int i = 1; i < argc; ++i) json = json || std::string(argv[i]) == "--json";
  buckle::cli::set_output_context(argc > 1 ? argv[1] : "", json);
  // A first argument that is neither an option nor a command: name it (CLI11 would only say
  // "A subcommand is required").
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known = known || sub->get_name() == argv[1];
      if (!names.empty()) names += ", ";
      names += sub->get_name();
    }
    if (!known)
      return buckle::cli::report_error(std::string("buckle: error: unknown command '") + argv[1] +
                                           "' (commands: " + names + "; buckle --help)",
                                       buckle::cli::kBadInput);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // CLI11's message on stderr
    return buckle::cli::report_error(std::string("buckle: error: ") + e.what(), buckle::cli::kBadInput, false);
  }
  for (const CLI::App* sub : app.get_subcommands()) {
    const buckle::cli::Handler& handler = handlers.at(sub);
    // Under MPI a rank whose peer failed (rank 0 reports the error) exits quietly; the job's
    // exit code is agreed in parallel::finalize().
    return buckle::cli::run_guarded([&] {
      try {
        return handler();
      } catch (const buckle::parallel::PeerFailed&) {
        return int{buckle::cli::kSuccess};
      }
    });
  }
  return buckle::cli::kBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  buckle::parallel::keep_freed_heap_for_reuse();  // heap_policy.h: no page-fault churn
  // MPI_Init only in an MPI build started by an MPI launcher with several processes
  // (engine/parallel/mpi_session.h); otherwise nothing happens here.
  const std::string problem = buckle::parallel::initialize(&argc, &argv);
  if (!problem.empty()) {
    std::cerr << "buckle: error: " << problem << "\n";
    return buckle::parallel::finalize(buckle::cli::kBadInput);
  }
  const int code = buckle::parallel::finalize(run_main(argc, argv));
  if (buckle::io::h5::library_damaged()) {
    // A results file failed to close, or HDF5 reported an error, e.g. on a damaged file
    // (hdf5_access.h): HDF5's exit handler could crash, or loop and complain, on what that left
    // in the library. Everything buckle writes is flushed or reported by now.
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    std::_Exit(code);
  }
  return code;
}
