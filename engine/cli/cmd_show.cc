// buckle show STUDY: the study as buckle resolves it, as TOML with units, descriptions and
// defaults marked; buckle show --keys-markdown: every study-file key as a Markdown table
// (study/study_show.h).

#include <cstdio>
#include <string>

#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/cli/study_arguments.h"
#include "engine/study/study_show.h"

namespace buckle::cli {

Handler add_show_command(CLI::App& app) {
  auto args = std::make_shared<StudyArguments>();
  auto keys = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "show",
      "The study as buckle resolves it, as TOML: every key with its value, [unit] and a one-line\n"
      "description, (default) where the file does not set it; then the sweep as resolved (sample\n"
      "count, what each parameter applies to). --keys-markdown: instead, every key a study file\n"
      "can set, with its default, unit and description, as a Markdown table (the README's).\n"
      "Examples:\n"
      "  buckle show studies/stiffness_tolerance_mc.toml\n"
      "  buckle show studies/paper_baseline.toml --set model.support_A.k_r_y=1000\n"
      "  buckle show --keys-markdown");
  CLI::Option* study = add_study_arguments(cmd, *args, false, "study file (TOML)");
  cmd->add_flag("--keys-markdown", *keys, "print every study-file key as a Markdown table (no STUDY)")->excludes(study);
  return [args, keys] {
    if (*keys) {
      std::fputs(study::study_keys_markdown().c_str(), stdout);
      return int{kSuccess};
    }
    if (args->path.empty()) throw CLI::RequiredError("STUDY (or --keys-markdown)");
    const study::StudyDefinition s = load_study(*args);
    std::fputs(study::show_study(s).c_str(), stdout);
    return int{kSuccess};
  };
}

}  // namespace buckle::cli
