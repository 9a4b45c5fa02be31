// buckle show STUDY: the study as buckle resolves it, as TOML with units, descriptions and
// defaults marked; buckle show --keys-markdown: every study-file key as a Markdown table
// (study/study_show.h).

#include <cstdio>
#include <string>

#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/study/study_parser.h"
#include "engine/study/study_show.h"

namespace buckle::cli {

Handler add_show_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto keys = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "show",
      "The study as buckle resolves it, as TOML: every key with its value, [unit] and a one-line\n"
      "description, (default) where the file does not set it; then the sweep as resolved (sample\n"
      "count, what each parameter applies to). --keys-markdown: instead, every key a study file\n"
      "can set, with its default, unit and description, as a Markdown table (the README's).\n"
      "Examples:\n"
      "  buckle show studies/stiffness_tolerance_mc.toml\n"
      "  buckle show --keys-markdown");
  CLI::Option* study = cmd->add_option("STUDY", *path, "study file (TOML)")->check(CLI::ExistingFile);
  cmd->add_flag("--keys-markdown", *keys, "print every study-file key as a Markdown table (no STUDY)")->excludes(study);
  return [path, keys] {
    if (*keys) {
      std::fputs(study::study_keys_markdown().c_str(), stdout);
      return int{kSuccess};
    }
    if (path->empty()) throw CLI::RequiredError("STUDY (or --keys-markdown)");
    const study::StudyDefinition s = study::parse_study_file(*path);
    std::fputs(study::show_study(s).c_str(), stdout);
    return int{kSuccess};
  };
}

}  // namespace buckle::cli
