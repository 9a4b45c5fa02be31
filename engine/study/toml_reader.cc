#include "engine/study/toml_reader.h"

#include <algorithm>
#include <cmath>

#include "engine/model/invalid_parameter.h"
#include "engine/study/suggestion.h"

namespace buckle::study {

SourcePosition position_of(const toml::node& node) {
  const auto& b = node.source().begin;
  return {static_cast<int>(b.line), static_cast<int>(b.column)};
}

std::string node_text(const toml::node& node) {
  if (auto d = node.as_floating_point()) return format_value(d->get());
  if (auto i = node.as_integer()) return std::to_string(i->get());
  if (auto s = node.as_string()) return "\"" + s->get() + "\"";
  if (auto b = node.as_boolean()) return b->get() ? "true" : "false";
  if (node.is_table()) return "{table}";
  if (auto a = node.as_array()) {
    // Element by element, not toml++'s printer: its column estimate for floats below 1 is
    // log10 of the value cast to size_t (undefined behaviour; toml++ 3.3.0, found by
    // tests/fuzz).
    std::string text = "[";
    for (size_t k = 0; k < a->size(); ++k) {
      if (k > 0) text += ", ";
      text += node_text(*a->get(k));
    }
    return text + "]";
  }
  if (node.is_date() || node.is_time() || node.is_date_time()) return "{date/time}";
  return "?";
}

TomlReader::TomlReader(const toml::table* table, std::string path_prefix, std::string file,
                       PositionMap& positions)
    : table_(table), prefix_(std::move(path_prefix)), file_(std::move(file)), positions_(positions) {}

const toml::node* TomlReader::take(std::string_view key) {
  known_.emplace_back(key);
  if (!table_) return nullptr;
  const toml::node* node = table_->get(key);
  if (node && !from_override(path(key))) positions_[path(key)] = position_of(*node);
  return node;
}

bool TomlReader::from_override(const std::string& full_path) const {
  const auto it = positions_.find(full_path);
  return it != positions_.end() && !it->second.source.empty();
}

SourcePosition TomlReader::where(const toml::node& node, const std::string& full_path) const {
  return from_override(full_path) ? positions_.at(full_path) : position_of(node);
}

void TomlReader::fail(const toml::node& node, std::string_view key, const std::string& reason) const {
  throw StudyFileError(file_, where(node, path(key)), path(key), node_text(node), reason);
}

std::string TomlReader::did_you_mean_text(const std::string& word, const std::vector<std::string>& c) {
  return did_you_mean(word, c);
}

void TomlReader::number(std::string_view key, double& value, std::string_view, std::string_view) {
  const toml::node* node = take(key);
  if (!node) return;
  if (auto d = node->as_floating_point())
    value = d->get();
  else if (auto i = node->as_integer())
    value = static_cast<double>(i->get());
  else
    fail(*node, key, "must be a number");
}

void TomlReader::integer(std::string_view key, int& value, std::string_view, std::string_view) {
  const toml::node* node = take(key);
  if (!node) return;
  auto i = node->as_integer();
  if (!i) fail(*node, key, "must be an integer");
  const int64_t v = i->get();
  if (v < -2147483647LL || v > 2147483647LL) fail(*node, key, "is out of the integer range");
  value = static_cast<int>(v);
}

void TomlReader::flag(std::string_view key, bool& value, std::string_view) {
  const toml::node* node = take(key);
  if (!node) return;
  auto b = node->as_boolean();
  if (!b) fail(*node, key, "must be true or false");
  value = b->get();
}

void TomlReader::text(std::string_view key, std::string& value, std::string_view) {
  const toml::node* node = take(key);
  if (!node) return;
  auto s = node->as_string();
  if (!s) fail(*node, key, "must be a string");
  value = s->get();
}

void TomlReader::number_list(std::string_view key, std::vector<double>& value, std::string_view,
                             std::string_view) {
  const toml::node* node = take(key);
  if (!node) return;
  auto a = node->as_array();
  if (!a) fail(*node, key, "must be an array of numbers");
  std::vector<double> out;
  for (const toml::node& e : *a) {
    if (auto d = e.as_floating_point())
      out.push_back(d->get());
    else if (auto i = e.as_integer())
      out.push_back(static_cast<double>(i->get()));
    else
      fail(e, key, "must contain numbers only");
  }
  value = std::move(out);
}

void TomlReader::finish() const {
  if (!table_) return;
  for (auto&& [k, node] : *table_) {
    const std::string name(k.str());
    if (std::find(known_.begin(), known_.end(), name) != known_.end()) continue;
    const auto& b = k.source().begin;
    const SourcePosition at = from_override(path(name))
                                  ? positions_.at(path(name))
                                  : SourcePosition{static_cast<int>(b.line), static_cast<int>(b.column)};
    throw StudyFileError(file_, at, path(name), node_text(node),
                         "unknown key" + did_you_mean(name, known_));
  }
}

}  // namespace buckle::study
