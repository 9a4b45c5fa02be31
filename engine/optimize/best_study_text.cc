#include "engine/optimize/best_study_text.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <toml++/toml.h>

#include "engine/optimize/number_text.h"
#include "engine/study/parameter_paths.h"
#include "engine/study/study_overrides.h"
#include "engine/study/toml_reader.h"

namespace buckle::study {
namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

std::string join(const std::vector<std::string>& parts, std::size_t first, std::size_t last) {
  std::string s;
  for (std::size_t k = first; k < last; ++k) s += (k > first ? "." : "") + parts[k];
  return s;
}

// Byte offsets of the text's lines (line 1 at index 0) and of positions given in code points.
class LineIndex {
 public:
  explicit LineIndex(const std::string& text) : text_(text) {
    starts_.push_back(0);
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') starts_.push_back(i + 1);
  }
  std::size_t lines() const { return starts_.size(); }
  // Start of line `line` (1-based); one past the last line: the end of the text.
  std::size_t line_start(std::size_t line) const {
    return line - 1 < starts_.size() ? starts_[line - 1] : text_.size();
  }
  // Byte offset of (line, column), column counted in code points from 1.
  std::size_t offset(const toml::source_position& p) const {
    std::size_t i = line_start(p.line);
    for (toml::source_index c = 1; c < p.column && i < text_.size(); ++c) {
      ++i;
      while (i < text_.size() && (static_cast<unsigned char>(text_[i]) & 0xC0) == 0x80) ++i;  // continuation bytes
    }
    return i;
  }
  // The leading spaces and tabs of line `line`.
  std::string indentation(std::size_t line) const {
    const std::size_t s = line_start(line);
    std::size_t e = s;
    while (e < text_.size() && (text_[e] == ' ' || text_[e] == '\t')) ++e;
    return text_.substr(s, e - s);
  }

 private:
  const std::string& text_;
  std::vector<std::size_t> starts_;
};

bool same_region(const toml::source_region& a, const toml::source_region& b) {
  return a.begin.line == b.begin.line && a.begin.column == b.begin.column && a.end.line == b.end.line &&
         a.end.column == b.end.column;
}

// How a (non-root) table came to be in the file.
enum class TableKind {
  header,    // [a.b] names exactly this table
  implicit,  // only as the parent of a deeper header ([a.b.c] makes a.b)
  dotted,    // by dotted keys (b.c = 1 under [a])
  inline_,   // { ... }
};

TableKind kind_of(const toml::table& t, const std::string& text, const LineIndex& lines) {
  if (t.is_inline()) return TableKind::inline_;
  const std::size_t at = lines.offset(t.source().begin);
  if (at >= text.size() || text[at] != '[') return TableKind::dotted;
  // A header's tables share its region; the one it names has no child of the same region.
  for (auto&& [key, child] : t) {
    (void)key;
    if ((child.is_table() || child.is_array()) && same_region(child.source(), t.source())) return TableKind::implicit;
  }
  return TableKind::header;
}

bool is_array_of_tables(const toml::node& n) {
  const toml::array* a = n.as_array();
  return a && !a->empty() && a->front().is_table() && !a->front().as_table()->is_inline();
}

// The last line holding a key of table `t`'s own section: its values (inline tables and
// arrays included) and the keys of its dotted sub-tables; not the tables of later headers.
std::size_t last_content_line(const toml::table& t, std::size_t header_line, const std::string& text,
                              const LineIndex& lines) {
  std::size_t last = header_line;
  for (auto&& [key, child] : t) {
    (void)key;
    if (const toml::table* sub = child.as_table(); sub && !sub->is_inline()) {
      if (kind_of(*sub, text, lines) == TableKind::dotted)
        last = std::max(last, last_content_line(*sub, header_line, text, lines));
    } else if (!is_array_of_tables(child)) {
      last = std::max<std::size_t>(last, child.source().end.line);
    }
  }
  return last;
}

std::string value_text(const TunedKey& k) {
  if (!k.value_text.empty()) return k.value_text;
  if (k.integer) return std::to_string(static_cast<long long>(std::llround(k.value)));
  return number_text(k.value, true);
}

std::string key_text(const std::vector<std::string>& parts, std::size_t first, std::size_t last) {
  std::string s;
  for (std::size_t k = first; k < last; ++k) {
    const std::string& p = parts[k];
    const bool bare = !p.empty() && std::all_of(p.begin(), p.end(), [](char c) {
      return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
    s += (k > first ? "." : "") + (bare ? p : "\"" + p + "\"");
  }
  return s;
}

struct Edit {
  std::size_t begin, end;  // bytes [begin, end) of the original text replaced by `text`
  std::string text;
  std::size_t order;       // insertion order among edits at the same place
};

// The nearest table at or above `depth` of `chain` (chain[0] = root) that owns a section: a
// header table or the root.
std::size_t owner_of(const std::vector<const toml::table*>& chain, std::size_t depth, const std::string& text,
                     const LineIndex& lines) {
  while (depth > 0 && kind_of(*chain[depth], text, lines) != TableKind::header) --depth;
  return depth;
}

void check_result(const std::string& result, const std::string& file, const std::vector<TunedKey>& keys) {
  toml::table parsed;
  try {
    parsed = toml::parse(result, std::string_view(file));
  } catch (const toml::parse_error& e) {
    throw std::logic_error("the best study text of " + file + " does not parse: " + std::string(e.description()));
  }
  for (const TunedKey& k : keys) {
    const toml::node_view<const toml::node> v = std::as_const(parsed).at_path(k.path);
    if (!k.value_text.empty()) {
      const toml::table expected = toml::parse("v = " + k.value_text);
      if (!v.node() || node_text(*v.node()) != node_text(*expected.get("v")))
        throw std::logic_error("the best study text of " + file + " does not hold " + k.path);
      continue;
    }
    const bool same = k.integer ? v.value<int64_t>() == std::llround(k.value)
                                : (v.is_floating_point() && *v.value<double>() == k.value);
    if (!same) throw std::logic_error("the best study text of " + file + " does not hold " + k.path);
  }
}

}  // namespace

std::string text_with_values(const std::string& text, const std::string& file, const std::vector<TunedKey>& keys) {
  const toml::table root = toml::parse(text, std::string_view(file));
  const LineIndex lines(text);
  std::vector<Edit> edits;
  // Tables appended at the end: path -> lines, in the order first needed.
  std::vector<std::pair<std::string, std::string>> appended;

  for (const TunedKey& k : keys) {
    const std::vector<std::string> parts = split_path(k.path);
    const std::string assignment_value = value_text(k);
    // The existing tables along the path.
    std::vector<const toml::table*> chain{&root};
    const toml::node* leaf = nullptr;
    for (std::size_t d = 0; d < parts.size(); ++d) {
      const toml::node* n = chain.back()->get(parts[d]);
      if (!n) break;
      if (d + 1 == parts.size()) {
        leaf = n;
      } else {
        if (!n->is_table()) throw std::logic_error(file + ": " + join(parts, 0, d + 1) + " is not a table");
        chain.push_back(n->as_table());
      }
    }
    if (leaf) {  // replace the value's text
      const toml::source_region r = leaf->source();
      if (r.begin.line != r.end.line || !(leaf->is_number()))
        throw std::logic_error(file + ": " + k.path + " is not a number on one line");
      edits.push_back({lines.offset(r.begin), lines.offset(r.end), assignment_value, edits.size()});
      continue;
    }
    // Absent: `depth` = the deepest existing table on the path (0 = root).
    const std::size_t depth = chain.size() - 1;
    const bool parent_exists = depth + 1 == parts.size();
    const TableKind kind = depth == 0 ? TableKind::header : kind_of(*chain[depth], text, lines);
    if (kind == TableKind::inline_) {
      // `, rest = value` before the closing brace (dotted keys are allowed in inline tables).
      const toml::table& t = *chain[depth];
      std::size_t close = lines.offset(t.source().end);  // one past the '}'
      while (close > 0 && text[close - 1] != '}') --close;
      const std::string item = key_text(parts, depth, parts.size()) + " = " + assignment_value;
      if (t.empty()) {
        edits.push_back({close - 1, close - 1, " " + item + " ", edits.size()});
      } else {
        std::size_t at = close - 1;  // after the last item's text
        while (at > 0 && (text[at - 1] == ' ' || text[at - 1] == '\t')) --at;
        edits.push_back({at, at, ", " + item, edits.size()});
      }
      continue;
    }
    if (kind == TableKind::dotted || (parent_exists && kind == TableKind::header)) {
      // A line in the section of the table's owner: the table itself (a header table or the
      // root) or the header (or root) whose dotted keys made it.
      const std::size_t owner = kind == TableKind::dotted ? owner_of(chain, depth, text, lines) : depth;
      const std::size_t header_line = owner == 0 ? 0 : chain[owner]->source().end.line;
      const std::size_t after = last_content_line(*chain[owner], header_line, text, lines);
      const std::string indent = after > 0 ? lines.indentation(after) : "";
      std::string line = indent + key_text(parts, owner, parts.size()) + " = " + assignment_value + "\n";
      const std::size_t at = lines.line_start(after + 1);  // after = 0: the top of the file
      if (at == text.size() && !text.empty() && text.back() != '\n') line = "\n" + line;
      edits.push_back({at, at, line, edits.size()});
      continue;
    }
    // The table is missing (or exists only as the parent of deeper headers): a new [table].
    const std::string table = key_text(parts, 0, parts.size() - 1);
    const std::string item = key_text(parts, parts.size() - 1, parts.size()) + " = " + assignment_value + "\n";
    auto it = std::find_if(appended.begin(), appended.end(), [&](const auto& a) { return a.first == table; });
    if (it == appended.end()) appended.push_back({table, item});
    else it->second += item;
  }

  std::stable_sort(edits.begin(), edits.end(), [](const Edit& a, const Edit& b) {
    return a.begin != b.begin ? a.begin < b.begin : a.order < b.order;
  });
  std::string out;
  std::size_t copied = 0;
  for (const Edit& e : edits) {
    if (e.begin < copied) throw std::logic_error(file + ": overlapping edits of the best study text");
    out.append(text, copied, e.begin - copied);
    out += e.text;
    copied = e.end;
  }
  out.append(text, copied, std::string::npos);
  if (!appended.empty()) {
    // A parent table before its sub-tables ([controller] before [controller.q]).
    std::stable_sort(appended.begin(), appended.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    if (!out.empty() && out.back() != '\n') out += "\n";
    for (const auto& [table, items] : appended) out += "\n[" + table + "]\n" + items;
  }
  check_result(out, file, keys);
  return out;
}

std::string study_text_with(const StudyDefinition& study, const std::vector<double>& values,
                            const std::string& comment) {
  StudyDefinition probe = study;
  const auto fields = numeric_fields(probe);
  std::vector<TunedKey> keys;
  for (std::size_t j = 0; j < study.optimize.variables.size(); ++j) {
    const OptimizeVariable& v = study.optimize.variables[j];
    keys.emplace_back(v.path, values.at(j), fields.at(v.path).is_integer);
    for (const std::string& t : v.tied) keys.emplace_back(t, values.at(j), fields.at(t).is_integer);
  }
  for (const OverriddenKey& o : overridden_keys(study.overrides))
    if (std::none_of(keys.begin(), keys.end(), [&](const TunedKey& k) { return k.path == o.path; }))
      keys.push_back(TunedKey::with_text(o.path, o.value_text));
  std::ostringstream out;
  std::istringstream comment_lines(comment);
  for (std::string line; std::getline(comment_lines, line);) out << "# " << line << "\n";
  out << "\n" << text_with_values(study.text, study.file, keys);
  return out.str();
}

}  // namespace buckle::study
