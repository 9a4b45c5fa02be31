#pragma once
// The study arguments every command that reads a study shares: the STUDY file ("-" reads it
// from standard input) and repeatable --set key=value overrides (study/study_overrides.h),
// validated like the file.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "engine/study/study_definition.h"

namespace buckle::cli {

struct StudyArguments {
  std::string path;               // "" = none given (the paper's defaults), "-" = stdin
  std::vector<std::string> sets;  // --set key=value, in order
};

// Adds STUDY (required or optional) and --set to `cmd`; returns the STUDY option.
CLI::Option* add_study_arguments(CLI::App* cmd, StudyArguments& a, bool required, const std::string& study_help);

// The arguments as a user types them again ("study.toml --set 'a.b=1'"), for hints such as
// the command that resumes a run.
std::string study_arguments_text(const StudyArguments& a);

// The study the arguments name, overrides applied and validated. Without a file: the paper's
// defaults (with the overrides). Standard input is refused under mpirun (only rank 0 has it).
study::StudyDefinition load_study(const StudyArguments& a);

}  // namespace buckle::cli
