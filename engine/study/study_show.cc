#include "engine/study/study_show.h"

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace buckle::study {
namespace {

// A TOML float that reads back as the same double (shortest round trip; "1.0", not "1").
std::string toml_number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, x);
  std::string s(b, r.ptr);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string toml_list(const std::vector<double>& v) {
  std::string list = "[";
  for (size_t i = 0; i < v.size(); ++i) list += (i ? ", " : "") + toml_number(v[i]);
  return list + "]";
}

template <class Enum>
std::string choice_names(ChoiceList<Enum> choices) {
  std::string names;
  for (const auto& [name, value] : choices) names += (names.empty() ? "" : " | ") + std::string(name);
  return names;
}

std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

// One table: its own keys first, then its sub-tables (TOML puts a table's keys before the
// headers of its sub-tables).
struct Section {
  std::string name;  // full dotted path, "" for the root
  std::vector<std::string> lines;
  std::vector<Section> subs;
};

class ShowVisitor {
 public:
  ShowVisitor(Section& section, const PositionMap& positions) : section_(section), positions_(positions) {}

  void number(std::string_view key, double& v, std::string_view unit, std::string_view doc) {
    add(key, toml_number(v), unit, doc);
  }
  void integer(std::string_view key, int& v, std::string_view unit, std::string_view doc) {
    add(key, std::to_string(v), unit, doc);
  }
  void flag(std::string_view key, bool& v, std::string_view doc) { add(key, v ? "true" : "false", "", doc); }
  void text(std::string_view key, std::string& v, std::string_view doc) { add(key, toml_string(v), "", doc); }
  void number_list(std::string_view key, std::vector<double>& v, std::string_view unit, std::string_view doc) {
    add(key, toml_list(v), unit, doc);
  }
  template <class Enum>
  void choice(std::string_view key, Enum& v, ChoiceList<Enum> choices, std::string_view doc) {
    add(key, toml_string(choice_name(v, choices)), "", std::string(doc) + " (" + choice_names(choices) + ")");
  }
  template <class Fn>
  void table(std::string_view key, Fn&& visit_sub) {
    section_.subs.push_back({path(key), {}, {}});
    ShowVisitor sub(section_.subs.back(), positions_);
    visit_sub(sub);
  }

 private:
  std::string path(std::string_view key) const {
    return section_.name.empty() ? std::string(key) : section_.name + "." + std::string(key);
  }
  void add(std::string_view key, const std::string& value, std::string_view unit, std::string_view doc) {
    std::string comment = "# ";
    if (!unit.empty() && unit != "1") comment.append("[").append(unit).append("] ");
    comment.append(doc);
    const auto at = positions_.find(path(key));
    if (at == positions_.end())
      comment += " (default)";
    else if (!at->second.source.empty())
      comment += " (" + at->second.source + ")";
    section_.lines.push_back(std::string(key) + " = " + value + "  " + comment);
  }

  Section& section_;
  const PositionMap& positions_;
};

void emit(const Section& s, std::string& out) {
  if (!s.name.empty()) out += "\n[" + s.name + "]\n";
  for (const std::string& line : s.lines) out += line + "\n";
  for (const Section& sub : s.subs) emit(sub, out);
}

const char* applies_to_words(AppliesTo a) {
  switch (a) {
    case AppliesTo::truth: return "truth: the simulated structure; the controller stays designed on the nominal model";
    case AppliesTo::design: return "design: the model the controller is designed on; the simulated structure stays nominal";
    case AppliesTo::both: return "both: the simulated structure and the design model";
  }
  return "?";
}

// The rows of study_keys_markdown: one per key, with its full path.
class KeysVisitor {
 public:
  KeysVisitor(std::string prefix, std::vector<std::string>& rows) : prefix_(std::move(prefix)), rows_(rows) {}

  void number(std::string_view key, double& v, std::string_view unit, std::string_view doc) {
    add(key, toml_number(v), unit, doc);
  }
  void integer(std::string_view key, int& v, std::string_view unit, std::string_view doc) {
    add(key, std::to_string(v), unit, doc);
  }
  void flag(std::string_view key, bool& v, std::string_view doc) { add(key, v ? "true" : "false", "", doc); }
  void text(std::string_view key, std::string& v, std::string_view doc) { add(key, toml_string(v), "", doc); }
  void number_list(std::string_view key, std::vector<double>& v, std::string_view unit, std::string_view doc) {
    add(key, toml_list(v), unit, doc);
  }
  template <class Enum>
  void choice(std::string_view key, Enum& v, ChoiceList<Enum> choices, std::string_view doc) {
    add(key, toml_string(choice_name(v, choices)), "", std::string(doc) + " (" + choice_names(choices) + ")");
  }
  template <class Fn>
  void table(std::string_view key, Fn&& visit_sub) {
    KeysVisitor sub(path(key), rows_);
    visit_sub(sub);
  }

 private:
  std::string path(std::string_view key) const { return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key); }
  static std::string cell(std::string_view text) {
    std::string out;
    for (char c : text) {
      if (c == '|') out += '\\';
      out += c;
    }
    return out;
  }
  void add(std::string_view key, const std::string& value, std::string_view unit, std::string_view doc) {
    rows_.push_back("| `" + cell(path(key)) + "` | `" + cell(value) + "` | " + cell(unit) + " | " + cell(doc) + " |");
  }

  std::string prefix_;
  std::vector<std::string>& rows_;
};

}  // namespace

std::string study_keys_markdown() {
  StudyDefinition defaults;  // what the reader starts from: every key at its default
  std::vector<std::string> rows;
  KeysVisitor v("", rows);
  defaults.visit(v);
  std::string out = "| key | default | unit | description |\n|---|---|---|---|\n";
  for (const std::string& row : rows) out += row + "\n";
  return out;
}

std::string show_study(const StudyDefinition& study) {
  StudyDefinition copy = study;  // visit() takes the fields by reference
  Section root;
  ShowVisitor v(root, study.positions);
  copy.visit(v);
  std::string out = "# " + study.file + " as buckle resolves it: every key, its value, [unit], what it is;\n"
                    "# (default) where the file does not set it, (--set ...) where the command line does.\n";
  emit(root, out);
  const SweepDefinition& sw = study.sweep;
  out += "\n[sweep]\nmethod = " + toml_string(to_string(sw.method)) + "\n";
  if (sw.method == SweepMethod::monte_carlo || sw.method == SweepMethod::latin_hypercube ||
      sw.method == SweepMethod::sobol_sequence)
    out += "samples = " + std::to_string(sw.samples) + "\n";
  out += "# " + std::to_string(sw.sample_count()) + " samples in the plan\n";
  for (const SweepParameter& p : sw.parameters) {
    out += "\n[[sweep.parameter]]\npath = " + toml_string(p.path) + "  # [" + p.unit + "] " + p.description + "\n";
    if (!p.tied.empty()) {
      std::string list;
      for (const std::string& t : p.tied) list += (list.empty() ? "" : ", ") + toml_string(t);
      out += "tie = [" + list + "]\n";
    }
    if (sw.method == SweepMethod::grid) {
      std::string list;
      for (double v : p.values) list += (list.empty() ? "" : ", ") + toml_number(v);
      out += "values = [" + list + "]  # as resolved (" + std::to_string(p.values.size()) + " values)\n";
    }
    if (p.path.rfind("model.", 0) == 0)
      out += "applies_to = " + toml_string(to_string(p.applies_to)) + "  # " + applies_to_words(p.applies_to) + "\n";
  }
  if (!study.optimize.variables.empty()) {
    const OptimizeDefinition& o = study.optimize;
    out += "\n# [optimize], as resolved: " + o.algorithm + ", at most " + std::to_string(o.max_evaluations) +
           " evaluations\n";
    for (const OptimizeVariable& v : o.variables)
      out += "#   " + v.path + " in [" + toml_number(v.low) + ", " + toml_number(v.high) + "] " + v.unit +
             (v.log_scale ? " (log scale)" : "") + ", start " + toml_number(v.start) + "\n";
  }
  return out;
}

}  // namespace buckle::study
