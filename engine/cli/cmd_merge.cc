// buckle merge OUT.h5 IN.h5... [--force] [--quiet]: the shards of one study (buckle run
// --shard K/N) joined into one results file equal to a single run's (engine/runner/merge.h).

#include <cstdio>
#include <string>
#include <vector>

#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/parallel/mpi_session.h"
#include "engine/runner/merge.h"

namespace buckle::cli {
namespace {

struct MergeCommandOptions {
  std::string output;
  std::vector<std::string> inputs;
  bool quiet = false;
  study::MergeOptions merge;
};

int run(const MergeCommandOptions& o) {
  if (parallel::rank() != 0) return kSuccess;  // started under mpirun: one process merges
  const study::MergeReport r = study::merge_results(o.output, o.inputs, o.merge);
  for (const std::string& w : r.warnings) std::fprintf(stderr, "buckle: warning: %s\n", w.c_str());
  if (!o.quiet)
    std::fprintf(stderr, "merged %d part(s) of '%s' into %s: %lld samples, %lld failed, %d trace slot(s)\n", r.parts,
                 r.study_name.c_str(), r.output.c_str(), r.samples, r.failed, r.trace_slots_used);
  return r.failed > 0 ? int{kSomeSamplesFailed} : int{kSuccess};
}

}  // namespace

Handler add_merge_command(CLI::App& app) {
  auto o = std::make_shared<MergeCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "merge",
      "Join the shards of one study (buckle run --shard K/N) into one results file, equal to a\n"
      "single run of the whole study (every row at its global position, summary and traces as\n"
      "one run makes them). Refuses parts of different studies, missing or repeated shards and\n"
      "unfinished parts (naming the command that finishes them).\n"
      "Exit code 0: merged, all samples ok; 1: merged, some samples failed; 2: bad input.\n"
      "Example: buckle merge results/mc.h5 part-1.h5 part-2.h5 part-3.h5");
  cmd->add_option("OUT", o->output, "merged results file")->required()->check(non_empty_path());
  cmd->add_option("IN", o->inputs, "the shards' results files (any order)")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--force", o->merge.force, "overwrite an existing OUT");
  cmd->add_flag("--quiet", o->quiet, "no summary line");
  return [o] { return run(*o); };
}

}  // namespace buckle::cli
