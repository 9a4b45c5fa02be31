// buckle show STUDY: the study as buckle resolves it, as TOML with units, descriptions and
// defaults marked (study/study_show.h).

#include <cstdio>
#include <string>

#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/study/study_parser.h"
#include "engine/study/study_show.h"

namespace buckle::cli {

Handler add_show_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "show",
      "The study as buckle resolves it, as TOML: every key with its value, [unit] and a one-line\n"
      "description, (default) where the file does not set it; then the sweep as resolved (sample\n"
      "count, what each parameter applies to).\n"
      "Example: buckle show studies/stiffness_tolerance_mc.toml");
  cmd->add_option("STUDY", *path, "study file (TOML)")->required()->check(CLI::ExistingFile);
  return [path] {
    const study::StudyDefinition s = study::parse_study_file(*path);
    std::fputs(study::show_study(s).c_str(), stdout);
    return int{kSuccess};
  };
}

}  // namespace buckle::cli
