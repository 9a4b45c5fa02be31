#include "engine/study/study_parser.h"

#include <fstream>
#include <iostream>
#include <sstream>

#include "engine/study/optimize_parser.h"
#include "engine/study/study_overrides.h"
#include "engine/study/sweep_parser.h"

namespace buckle::study {

StudyDefinition parse_study_text(const std::string& text, const std::string& file_name,
                                 const std::vector<std::string>& overrides) {
  StudyDefinition s;
  s.file = file_name;
  s.text = text;
  s.overrides = overrides;
  toml::table root;
  try {
    root = toml::parse(text, file_name);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw StudyFileError(file_name, {static_cast<int>(b.line), static_cast<int>(b.column)}, "", "",
                         "TOML syntax error: " + std::string(e.description()));
  }
  apply_overrides(root, overrides, s.positions);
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

StudyDefinition parse_study_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::ostringstream buffer;
  if (path == "-") {
    buffer << std::cin.rdbuf();
    return parse_study_text(buffer.str(), kStandardInput, overrides);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StudyFileError(path, {}, "", "", "cannot open the study file");
  buffer << in.rdbuf();
  return parse_study_text(buffer.str(), path, overrides);
}

}  // namespace buckle::study
