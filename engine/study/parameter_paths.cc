#include "engine/study/parameter_paths.h"

#include <cmath>

#include "engine/model/invalid_parameter.h"

namespace buckle::study {
namespace {

class Collector {
 public:
  Collector(std::map<std::string, NumericField>* numeric, std::vector<std::string>* all,
            std::string prefix = "")
      : numeric_(numeric), all_(all), prefix_(std::move(prefix)) {}

  void number(std::string_view key, double& value, std::string_view unit, std::string_view) {
    add(key, unit, &value, nullptr);
  }
  void integer(std::string_view key, int& value, std::string_view unit, std::string_view) {
    add(key, unit, nullptr, &value);
  }
  void flag(std::string_view key, bool&, std::string_view) { other(key); }
  void text(std::string_view key, std::string&, std::string_view) { other(key); }
  void number_list(std::string_view key, std::vector<double>&, std::string_view, std::string_view) {
    other(key);
  }
  template <class Enum>
  void choice(std::string_view key, Enum&, ChoiceList<Enum>, std::string_view) {
    other(key);
  }
  template <class Fn>
  void table(std::string_view key, Fn&& fn) {
    Collector sub(numeric_, all_, prefix_ + std::string(key) + ".");
    fn(sub);
  }

 private:
  void add(std::string_view key, std::string_view unit, double* r, int* i) {
    const std::string path = prefix_ + std::string(key);
    if (all_) all_->push_back(path);
    if (numeric_) (*numeric_)[path] = NumericField{path, std::string(unit), i != nullptr, r, i};
  }
  void other(std::string_view key) {
    if (all_) all_->push_back(prefix_ + std::string(key));
  }
  std::map<std::string, NumericField>* numeric_;
  std::vector<std::string>* all_;
  std::string prefix_;
};

}  // namespace

void NumericField::set(double value) const {
  if (real) {
    *real = value;
    return;
  }
  if (!std::isfinite(value) || value != std::round(value) || std::abs(value) > 2147483647.0)
    throw InvalidParameter(path, format_value(value), "must be an integer");
  *integer = static_cast<int>(value);
}

std::map<std::string, NumericField> numeric_fields(StudyDefinition& study) {
  std::map<std::string, NumericField> out;
  Collector c(&out, nullptr);
  study.visit(c);
  return out;
}

std::vector<std::string> numeric_paths() {
  StudyDefinition s;
  std::vector<std::string> out;
  for (auto& [path, f] : numeric_fields(s)) out.push_back(path);
  return out;
}

std::vector<std::string> all_paths() {
  StudyDefinition s;
  std::vector<std::string> out;
  Collector c(nullptr, &out);
  s.visit(c);
  return out;
}

}  // namespace buckle::study
