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

// Walks a field list (model/field_visitor.h) and hands every key to
// sink.key(table, key, value, unit, doc), its value as TOML text, and every table's dotted path
// to sink.table(path) where the table starts (tables before their sub-tables).
template <class Sink>
class FieldTextVisitor {
 public:
  FieldTextVisitor(std::string table, Sink& sink) : table_(std::move(table)), sink_(sink) {}

  void number(std::string_view key, double& v, std::string_view unit, std::string_view doc) {
    sink_.key(table_, key, toml_number(v), unit, doc);
  }
  void integer(std::string_view key, int& v, std::string_view unit, std::string_view doc) {
    sink_.key(table_, key, std::to_string(v), unit, doc);
  }
  void flag(std::string_view key, bool& v, std::string_view doc) { sink_.key(table_, key, v ? "true" : "false", "", doc); }
  void text(std::string_view key, std::string& v, std::string_view doc) { sink_.key(table_, key, toml_string(v), "", doc); }
  void number_list(std::string_view key, std::vector<double>& v, std::string_view unit, std::string_view doc) {
    sink_.key(table_, key, toml_list(v), unit, doc);
  }
  template <class Enum>
  void choice(std::string_view key, Enum& v, ChoiceList<Enum> choices, std::string_view doc) {
    sink_.key(table_, key, toml_string(choice_name(v, choices)), "", std::string(doc) + " (" + choice_names(choices) + ")");
  }
  template <class Fn>
  void table(std::string_view key, Fn&& visit_sub) {
    const std::string path = dotted(table_, key);
    sink_.table(path);
    FieldTextVisitor sub(path, sink_);
    visit_sub(sub);
  }

  static std::string dotted(const std::string& table, std::string_view key) {
    return table.empty() ? std::string(key) : table + "." + std::string(key);
  }

 private:
  std::string table_;
  Sink& sink_;
};

// show_study's TOML: one section per table in the order the tables start, each with its own
// keys (TOML puts a table's keys before the headers of its sub-tables, and a table starts
// before its sub-tables, so this order is valid).
struct Section {
  std::string name;  // full dotted path, "" for the root
  std::vector<std::string> lines;
};

struct ShowSink {
  const PositionMap& positions;
  std::vector<Section> sections{Section{}};

  Section& section(const std::string& name) {
    for (Section& s : sections)
      if (s.name == name) return s;
    return sections.emplace_back(Section{name, {}});
  }
  void table(const std::string& path) { section(path); }
  void key(const std::string& table, std::string_view key, const std::string& value, std::string_view unit,
           std::string_view doc) {
    std::string comment = "# ";
    if (!unit.empty() && unit != "1") comment.append("[").append(unit).append("] ");
    comment.append(doc);
    const auto at = positions.find(FieldTextVisitor<ShowSink>::dotted(table, key));
    if (at == positions.end())
      comment += " (default)";
    else if (!at->second.source.empty())
      comment += " (" + at->second.source + ")";
    section(table).lines.push_back(std::string(key) + " = " + value + "  " + comment);
  }
  std::string text() const {
    std::string out;
    for (const Section& s : sections) {
      if (!s.name.empty()) out += "\n[" + s.name + "]\n";
      for (const std::string& line : s.lines) out += line + "\n";
    }
    return out;
  }
};

const char* applies_to_words(AppliesTo a) {
  switch (a) {
    case AppliesTo::truth: return "truth: the simulated structure; the controller stays designed on the nominal model";
    case AppliesTo::design: return "design: the model the controller is designed on; the simulated structure stays nominal";
    case AppliesTo::both: return "both: the simulated structure and the design model";
  }
  return "?";
}

// The rows of study_keys_markdown: one per key, with its full path.
struct KeysSink {
  std::vector<std::string> rows;

  static std::string cell(std::string_view text) {
    std::string out;
    for (char c : text) {
      if (c == '|') out += '\\';
      out += c;
    }
    return out;
  }
  void table(const std::string&) {}
  void key(const std::string& table, std::string_view key, const std::string& value, std::string_view unit,
           std::string_view doc) {
    rows.push_back("| `" + cell(FieldTextVisitor<KeysSink>::dotted(table, key)) + "` | `" + cell(value) + "` | " +
                   cell(unit) + " | " + cell(doc) + " |");
  }
};

}  // namespace

std::string study_keys_markdown() {
  StudyDefinition defaults;  // what the reader starts from: every key at its default
  KeysSink sink;
  FieldTextVisitor<KeysSink> v("", sink);
  defaults.visit(v);
  std::string out = "| key | default | unit | description |\n|---|---|---|---|\n";
  for (const std::string& row : sink.rows) out += row + "\n";
  return out;
}

std::string show_study(const StudyDefinition& study) {
  StudyDefinition copy = study;  // visit() takes the fields by reference
  ShowSink sink{study.positions};
  FieldTextVisitor<ShowSink> v("", sink);
  copy.visit(v);
  std::string out = "# " + study.file + " as buckle resolves it: every key, its value, [unit], what it is;\n"
                    "# (default) where the file does not set it, (--set ...) where the command line does.\n";
  out += sink.text();
  const SweepDefinition& sw = study.sweep;
  out += "\n[sweep]\nmethod = " + toml_string(to_string(sw.method)) + "\n";
  if (sw.method == SweepMethod::monte_carlo || sw.method == SweepMethod::latin_hypercube ||
      sw.method == SweepMethod::sobol_sequence || sw.method == SweepMethod::nested)
    out += "samples = " + std::to_string(sw.samples) + (sw.method == SweepMethod::nested ? "  # inner samples per outer point" : "") + "\n";
  if (sw.method == SweepMethod::nested) {
    long long points = 1;
    for (const SweepParameter& p : sw.outer) points *= static_cast<long long>(p.values.size());
    out += "# " + std::to_string(points) + " outer points x " + std::to_string(sw.samples) + " inner samples\n";
  }
  if (sw.method == SweepMethod::sobol) {
    out += "samples = " + std::to_string(sw.samples) + "  # base size N\n";
    out += "bootstrap = " + std::to_string(sw.bootstrap) + "  # resamples of the indices' 95 % intervals\n";
    out += "# Saltelli design: N (P + 2) = " + std::to_string(sw.samples) + " x " +
           std::to_string(sw.parameters.size() + 2) + " evaluations (A, B and one AB^(j) per parameter)\n";
  }
  if (sw.method == SweepMethod::morris)
    out += "samples = " + std::to_string(sw.samples) + "  # trajectories r\nlevels = " +
           std::to_string(sw.morris_levels) + "  # grid levels p, step Delta = p / (2 (p - 1))\nbootstrap = " +
           std::to_string(sw.bootstrap) + "  # resamples of the mu* intervals\n# r (P + 1) = " +
           std::to_string(sw.samples) + " x " + std::to_string(sw.parameters.size() + 1) + " evaluations\n";
  out += "# " + std::to_string(sw.sample_count()) + " samples in the plan\n";
  for (const SweepParameter& p : sw.outer) {
    out += "\n[[sweep.outer]]\npath = " + toml_string(p.path) + "  # [" + p.unit + "] " + p.description + "\n";
    if (!p.tied.empty()) {
      std::string list;
      for (const std::string& t : p.tied) list += (list.empty() ? "" : ", ") + toml_string(t);
      out += "tie = [" + list + "]\n";
    }
    out += "values = " + toml_list(p.values) + "  # as resolved (" + std::to_string(p.values.size()) + " values)\n";
    if (p.path.rfind("model.", 0) == 0)
      out += "applies_to = " + toml_string(to_string(p.applies_to)) + "  # " + applies_to_words(p.applies_to) + "\n";
  }
  for (const SweepParameter& p : sw.parameters) {
    out += "\n[[sweep.parameter]]\npath = " + toml_string(p.path) + "  # [" + p.unit + "] " + p.description + "\n";
    if (!p.tied.empty()) {
      std::string list;
      for (const std::string& t : p.tied) list += (list.empty() ? "" : ", ") + toml_string(t);
      out += "tie = [" + list + "]\n";
    }
    if (sw.method == SweepMethod::grid)
      out += "values = " + toml_list(p.values) + "  # as resolved (" + std::to_string(p.values.size()) + " values)\n";
    if (p.path.rfind("model.", 0) == 0)
      out += "applies_to = " + toml_string(to_string(p.applies_to)) + "  # " + applies_to_words(p.applies_to) + "\n";
  }
  if (sw.copula) {  // [sweep.copula]: the requested matrix as a key, the copula's own as a comment
    const CopulaSpec& c = *sw.copula;
    const size_t k = c.columns.size();
    auto matrix = [k](const std::vector<double>& m) {
      std::string text = "[";
      for (size_t a = 0; a < k; ++a)
        text += (a ? ", " : "") + toml_list(std::vector<double>(m.begin() + static_cast<std::ptrdiff_t>(a * k),
                                                                 m.begin() + static_cast<std::ptrdiff_t>((a + 1) * k)));
      return text + "]";
    };
    std::string names;
    for (size_t j : c.columns) names += (names.empty() ? "" : ", ") + toml_string(sw.parameters.at(j).path);
    out += "\n[sweep.copula]  # Gaussian copula: these parameters are dependent, their marginals as above\n";
    out += "parameters = [" + names + "]\n";
    out += "rank_correlation = " + matrix(c.rank_correlation) + "  # requested Spearman rank correlation rho_S\n";
    out += "# normal_correlation = " + matrix(c.normal_correlation) + "  # the copula's R_ab = 2 sin(pi rho_S,ab / 6)\n";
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
