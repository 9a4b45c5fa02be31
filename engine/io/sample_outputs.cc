#include "engine/io/sample_outputs.h"

#include <cmath>
#include <stdexcept>

namespace buckle::io {
namespace {

struct Declarations {
  std::vector<OutputDeclaration>& out;
  void number(const OutputInfo& info, const double&) { out.push_back({info, OutputKind::number, {}}); }
  void integer(const OutputInfo& info, const int&) { out.push_back({info, OutputKind::integer, {}}); }
  void choice(const OutputInfo& info, const std::string&, ChoiceValues choices) {
    out.push_back({info, OutputKind::choice, std::vector<std::string_view>(choices)});
  }
};

struct ToJson {
  nlohmann::json& j;
  void number(const OutputInfo& info, double v) {
    j[std::string(info.name)] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
  }
  void integer(const OutputInfo& info, int v) { j[std::string(info.name)] = v; }
  void choice(const OutputInfo& info, const std::string& v, ChoiceValues) { j[std::string(info.name)] = v; }
};

}  // namespace

const std::vector<OutputDeclaration>& sample_output_list() {
  static const std::vector<OutputDeclaration> list = [] {
    std::vector<OutputDeclaration> out;
    const SampleOutputs none;
    visit_sample_outputs(none, Declarations{out});
    for (const OutputDeclaration& d : out)
      if (d.info.summary == Summary::statistics && (d.kind != OutputKind::number || d.info.spearman.empty()))
        throw std::logic_error("sample output " + std::string(d.info.name) +
                               ": Summary::statistics needs a number and a Spearman dataset name");
    return out;
  }();
  return list;
}

const std::vector<std::string>& summarised_outputs() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const OutputDeclaration& d : sample_output_list())
      if (d.info.summary == Summary::statistics) out.emplace_back(d.info.name);
    return out;
  }();
  return names;
}

std::size_t summarised_position(std::string_view name) {
  const std::vector<std::string>& names = summarised_outputs();
  for (std::size_t q = 0; q < names.size(); ++q)
    if (names[q] == name) return q;
  throw std::out_of_range("'" + std::string(name) + "' is not a summarised sample output");
}

nlohmann::json sample_outputs_json(const SampleOutputs& outputs) {
  nlohmann::json j = nlohmann::json::object();
  visit_sample_outputs(outputs, ToJson{j});
  return j;
}

}  // namespace buckle::io
