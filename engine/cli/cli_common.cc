#include "engine/cli/cli_common.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>

#include "engine/control/gain_schedule.h"
#include "engine/io/results_file.h"
#include "engine/runner/batch_runner.h"
#include "engine/model/invalid_parameter.h"
#include "engine/numerics/numerical_failure.h"
#include "engine/study/study_file_error.h"

namespace buckle::cli {

int run_guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const study::StudyFileError& e) {
    std::cerr << "buckle: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const InvalidParameter& e) {
    std::cerr << "buckle: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const study::RunInputError& e) {
    std::cerr << "buckle: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const io::ResultsFileError& e) {
    // Existing output without --force, unwritable path, not a results file, a damaged one, a
    // disk that is full: the user's input or environment, which the message names.
    std::cerr << "buckle: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const control::DesignFailure& e) {
    // The study's controller cannot be designed (CARE refuses the weights, singular modal
    // filter): a property of the input, reported as such.
    std::cerr << "buckle: error: controller design: " << e.what() << "\n";
    return kBadInput;
  } catch (const numerics::NumericalFailure& e) {
    // A solver that cannot do its work for these numbers (numerical_failure.h): the input's.
    std::cerr << "buckle: error: the study's numbers cannot be computed: " << e.what() << "\n";
    return kBadInput;
  } catch (const CLI::Error& e) {
    // Arguments checked in a command body after parsing (e.g. --shard K/N): bad input too.
    std::cerr << "buckle: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "buckle: internal error: " << e.what() << "\n";
    return kInternalError;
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

void print_json(const nlohmann::json& j, bool timing) {
  if (timing) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  nlohmann::json copy = j;
  erase_timing(copy);
  std::cout << copy.dump(2) << "\n";
}

nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

}  // namespace buckle::cli
