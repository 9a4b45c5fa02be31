// buckle check-results FILE.h5 [--json]: validates a results file against the results schema
// compiled into this binary (results_schema/results.v<N>.json of the file's version).

#include <cstdio>
#include <memory>
#include <string>

#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/io/check_results.h"

namespace buckle::cli {
namespace {

struct CheckResultsOptions {
  std::string path;
  bool json = false;
};

int run_check_results(const CheckResultsOptions& o) {
  const io::CheckReport report = io::check_results_file(o.path);
  if (o.json) {
    nlohmann::json j;
    j["file"] = o.path;
    j["ok"] = report.ok();
    j["problems"] = report.problems;
    j["summary"] = report.summary;
    j["facts"] = report.facts.is_null() ? nlohmann::json::object() : report.facts;
    print_json(j);
  } else if (report.ok()) {
    std::printf("ok: %s: %s\n", o.path.c_str(), report.summary.c_str());
  } else {
    for (const std::string& p : report.problems) std::printf("%s: %s\n", o.path.c_str(), p.c_str());
    std::printf("%s: %zu problem%s (schema results.v1)\n", o.path.c_str(), report.problems.size(),
                report.problems.size() == 1 ? "" : "s");
  }
  return report.ok() ? kSuccess : kBadInput;
}

}  // namespace

Handler add_check_results_command(CLI::App& app) {
  auto o = std::make_shared<CheckResultsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check-results",
      "Validate a results file against the results schema of its version (results_schema/\n"
      "results.v<N>.json, built in): groups, datasets, attributes, dtypes, shapes, units, enums of completed rows.\n"
      "Exit 0 and 'ok: ...' if valid; exit 2 and one line per problem otherwise.\n"
      "Example: buckle check-results results.h5");
  cmd->add_option("FILE", o->path, "results file (HDF5)")->required();
  cmd->add_flag("--json", o->json, "print {file, ok, problems, summary, facts} as JSON");
  return [o] { return run_check_results(*o); };
}

}  // namespace buckle::cli
