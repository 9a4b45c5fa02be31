#pragma once
// Each subcommand registers itself on the CLI11 app and returns the handler that runs it.

#include <CLI/CLI.hpp>
#include <functional>

namespace buckle::cli {

using Handler = std::function<int()>;

Handler add_model_command(CLI::App& app);
Handler add_simulate_command(CLI::App& app);
Handler add_stability_command(CLI::App& app);
Handler add_design_command(CLI::App& app);
Handler add_run_command(CLI::App& app);
Handler add_optimize_command(CLI::App& app);
Handler add_check_results_command(CLI::App& app);
Handler add_merge_command(CLI::App& app);
Handler add_show_command(CLI::App& app);
Handler add_export_command(CLI::App& app);

}  // namespace buckle::cli
