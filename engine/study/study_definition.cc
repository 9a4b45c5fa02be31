#include "engine/study/study_definition.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/model/invalid_parameter.h"
#include "engine/study/optimize_parser.h"
#include "engine/study/sweep_parser.h"

namespace buckle::study {

SourcePosition StudyDefinition::position_of_path(const std::string& path) const {
  std::string p = path;
  while (!p.empty()) {
    if (auto it = positions.find(p); it != positions.end()) return it->second;
    const auto dot = p.rfind('.');
    if (dot == std::string::npos) break;
    p.resize(dot);
  }
  return {};
}

StudyFileError StudyDefinition::located(const InvalidParameter& e) const {
  return StudyFileError(file, position_of_path(e.field()), e.field(), e.value(), e.reason());
}

void StudyDefinition::validate() const {
  try {
    model.validate();
    imperfection.validate();
    load.validate();
    controller.validate();
    simulation.validate();
    evaluate.validate();
  } catch (const InvalidParameter& e) {
    throw located(e);
  }
}

StudyDefinition parse_study_text(const std::string& text, const std::string& file_name) {
  StudyDefinition s;
  s.file = file_name;
  s.text = text;
  toml::table root;
  try {
    root = toml::parse(text, file_name);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw StudyFileError(file_name, {static_cast<int>(b.line), static_cast<int>(b.column)}, "", "",
                         "TOML syntax error: " + std::string(e.description()));
  }
  TomlReader reader(&root, "", file_name, s.positions);
  s.visit(reader);
  const toml::node* sweep = reader.take("sweep");
  const toml::node* optimize = reader.take("optimize");
  reader.finish();
  s.validate();
  s.sweep = parse_sweep(sweep, s);  // after validate: tolerances refer to valid nominal values
  s.optimize = parse_optimize(optimize, s);
  return s;
}

StudyDefinition parse_study_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StudyFileError(path, {}, "", "", "cannot open the study file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse_study_text(buffer.str(), path);
}

StudyDefinition default_study() {
  StudyDefinition s;
  s.study.name = "paper_defaults";
  s.validate();
  return s;
}

}  // namespace buckle::study
