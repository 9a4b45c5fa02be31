#include "engine/cli/study_arguments.h"

#include "engine/parallel/mpi_session.h"
#include "engine/study/study_parser.h"

namespace buckle::cli {

CLI::Option* add_study_arguments(CLI::App* cmd, StudyArguments& a, bool required, const std::string& study_help) {
  const CLI::Validator file_or_stdin(
      [](std::string& path) { return path == "-" ? std::string() : CLI::ExistingFile(path); }, "FILE|-");
  CLI::Option* study = cmd->add_option("STUDY", a.path, study_help + " ('-' reads it from standard input)")
                           ->check(file_or_stdin);
  if (required) study->required();
  cmd->add_option("--set", a.sets,
                  "override a study key, validated like the file (repeatable): the value is TOML, a bare word a "
                  "string, e.g. --set model.support_A.k_r_y=200 --set controller.kind=lqr")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  return study;
}

namespace {
// Single-quoted for a POSIX shell where it holds anything but [A-Za-z0-9_./=+,:-].
std::string shell_word(const std::string& w) {
  const bool plain = !w.empty() && w.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./=+,:-") == std::string::npos;
  if (plain) return w;
  std::string q = "'";
  for (const char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

std::string study_arguments_text(const StudyArguments& a) {
  std::string s = shell_word(a.path);
  for (const std::string& set : a.sets) s += " --set " + shell_word(set);
  return s;
}

study::StudyDefinition load_study(const StudyArguments& a) {
  if (a.path == "-" && parallel::active())
    throw study::StudyFileError(study::kStandardInput, {}, "", "",
                                "a study from standard input cannot be used under mpirun (only rank 0 reads it): "
                                "give the study file");
  if (!a.path.empty()) return study::parse_study_file(a.path, a.sets);
  if (a.sets.empty()) return study::default_study();
  study::StudyDefinition s = study::parse_study_text("[study]\nname = \"paper_defaults\"\n", "(defaults)", a.sets);
  return s;
}

}  // namespace buckle::cli
