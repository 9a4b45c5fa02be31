// buckle show STUDY: the study as buckle resolves it, as TOML with units, descriptions and
// defaults marked (study/study_show.h).

#include <cstdio>
#include <string>

#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/cli/study_arguments.h"
#include "engine/study/study_show.h"

namespace buckle::cli {

Handler add_show_command(CLI::App& app) {
  auto args = std::make_shared<StudyArguments>();
  CLI::App* cmd = app.add_subcommand(
      "show",
      "The study as buckle resolves it, as TOML: every key with its value, [unit] and a one-line\n"
      "description, (default) where the file does not set it; then the sweep as resolved (sample\n"
      "count, what each parameter applies to).\n"
      "Example: buckle show studies/stiffness_tolerance_mc.toml");
  add_study_arguments(cmd, *args, true, "study file (TOML)");
  return [args] {
    const study::StudyDefinition s = load_study(*args);
    std::fputs(study::show_study(s).c_str(), stdout);
    return int{kSuccess};
  };
}

}  // namespace buckle::cli
