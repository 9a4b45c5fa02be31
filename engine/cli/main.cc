// buckle: one CLI for active buckling control studies (Schaeffner & Platz 2016).

#include <CLI/CLI.hpp>
#include <iostream>
#include <map>

#include "buckle_version.h"
#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"

int main(int argc, char** argv) {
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return buckle::cli::kBadInput;
  }
  for (const CLI::App* sub : app.get_subcommands())
    return buckle::cli::run_guarded(handlers.at(sub));
  return buckle::cli::kBadInput;
}
