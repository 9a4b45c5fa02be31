#include "engine/cli/cli_common.h"

#include "buckle_version.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>

#include "engine/control/gain_schedule.h"
#include "engine/io/csv_export.h"
#include "engine/io/results_file.h"
#include "engine/runner/batch_runner.h"
#include "engine/model/invalid_parameter.h"
#include "engine/numerics/numerical_failure.h"
#include "engine/study/study_file_error.h"

namespace buckle::cli {
namespace {

struct OutputContext {
  std::string command;
  bool json = false;
};

OutputContext& output_context() {
  static OutputContext c;
  return c;
}

// The identity members every JSON object starts with.
nlohmann::json identified(const nlohmann::json& j, const std::string& schema) {
  nlohmann::json out = {{"buckle_version", BUCKLE_VERSION}, {"schema", schema}};
  for (auto& [key, value] : j.items()) out[key] = value;
  return out;
}

}  // namespace

int report_error(const std::string& line, int code, bool to_stderr) {
  if (to_stderr) std::cerr << line << "\n";
  if (output_context().json) {
    const nlohmann::json j = identified({{"error", {{"message", line}, {"exit_code", code}}}}, "buckle-error/1");
    std::cout << j.dump(2) << "\n";
  }
  return code;
}

void set_output_context(const std::string& command, bool json) { output_context() = {command, json}; }

int run_guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const study::StudyFileError& e) {
    return report_error(std::string("buckle: error: ") + e.what(), kBadInput);
  } catch (const InvalidParameter& e) {
    return report_error(std::string("buckle: error: ") + e.what(), kBadInput);
  } catch (const study::RunInputError& e) {
    return report_error(std::string("buckle: error: ") + e.what(), kBadInput);
  } catch (const io::ResultsFileError& e) {
    // Existing output without --force, unwritable path, not a results file, a damaged one, a
    // disk that is full: the user's input or environment, which the message names.
    return report_error(std::string("buckle: error: ") + e.what(), kBadInput);
  } catch (const io::ExportInputError& e) {
    // buckle export: a column the file does not have, an output that exists or cannot be written.
    return report_error(std::string("buckle: error: ") + e.what(), kBadInput);
  } catch (const control::DesignFailure& e) {
    // The study's controller cannot be designed (CARE refuses the weights, singular modal
    // filter): a property of the input, reported as such.
    return report_error(std::string("buckle: error: controller design: ") + e.what(), kBadInput);
  } catch (const numerics::NumericalFailure& e) {
    // A solver that cannot do its work for these numbers (numerical_failure.h): the input's.
    return report_error(std::string("buckle: error: the study's numbers cannot be computed: ") + e.what(), kBadInput);
  } catch (const CLI::Error& e) {
    // Arguments checked in a command body after parsing (e.g. --shard K/N): bad input too.
    return report_error(std::string("buckle: error: ") + e.what(), kBadInput);
  } catch (const std::exception& e) {
    return report_error(std::string("buckle: internal error: ") + e.what(), kInternalError);
  }
}

const CLI::Validator& non_empty_path() {
  static const CLI::Validator v(
      [](const std::string& value) {
        return value.empty() ? std::string("is empty: give a file name, or leave the option out for the default")
                             : std::string();
      },
      "FILE");
  return v;
}

namespace {

void erase_timing(nlohmann::json& j) {
  if (j.is_object()) {
    j.erase("wall_time_s");
    for (auto& [key, value] : j.items()) erase_timing(value);
  } else if (j.is_array()) {
    for (nlohmann::json& e : j) erase_timing(e);
  }
}

}  // namespace

int json_schema_version(const std::string& command) {
  return command == "simulate" ? 2 : 1;  // simulate/2: the ramp's normal end is "deflection_limit_reached"
}

void print_json(const nlohmann::json& j, bool timing) {
  const std::string& command = output_context().command;
  nlohmann::json out =
      j.is_object() ? identified(j, "buckle-" + command + "/" + std::to_string(json_schema_version(command))) : j;
  if (!timing) erase_timing(out);
  std::cout << out.dump(2) << "\n";
}

}  // namespace buckle::cli
