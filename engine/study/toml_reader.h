#pragma once
// Field visitor (field_visitor.h) that reads a TOML table into parameter structs.
//
// - a key absent from the file keeps the struct's default;
// - a key present with the wrong type, an unknown key (with a "did you mean" suggestion) or a
//   choice outside its list throws StudyFileError naming file, line:column, key and value;
// - every key read is recorded with its source position (positions()), so that a later
//   validate() failure on a field path can be reported at the line where the user wrote it
//   (or at the `--set` override that gave it: study_overrides.h).

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <vector>

#include "engine/model/field_visitor.h"
#include "engine/study/study_file_error.h"

namespace buckle::study {

using PositionMap = std::map<std::string, SourcePosition>;  // full key path -> position

class TomlReader {
 public:
  // `table` may be null (the table is absent from the file): every field keeps its default.
  TomlReader(const toml::table* table, std::string path_prefix, std::string file,
             PositionMap& positions);

  void number(std::string_view key, double& value, std::string_view unit, std::string_view doc);
  void integer(std::string_view key, int& value, std::string_view unit, std::string_view doc);
  void flag(std::string_view key, bool& value, std::string_view doc);
  void text(std::string_view key, std::string& value, std::string_view doc);
  void number_list(std::string_view key, std::vector<double>& value, std::string_view unit,
                   std::string_view doc);

  template <class Enum>
  void choice(std::string_view key, Enum& value, ChoiceList<Enum> choices, std::string_view doc) {
    (void)doc;
    const toml::node* node = take(key);
    if (!node) return;
    const auto s = node->value<std::string>();
    if (s) {
      for (const auto& [name, v] : choices)
        if (name == *s) {
          value = v;
          return;
        }
    }
    std::vector<std::string> names;
    std::string list;
    for (const auto& [name, v] : choices) {
      names.emplace_back(name);
      list += (list.empty() ? "" : ", ") + std::string(name);
    }
    fail(*node, key, s ? "must be one of: " + list + (s ? did_you_mean_text(*s, names) : "")
                       : "must be a string, one of: " + list);
  }

  template <class Fn>
  void table(std::string_view key, Fn&& visit_sub) {
    const toml::node* node = take(key);
    if (node && !node->is_table()) fail(*node, key, "must be a table");
    TomlReader sub(node ? node->as_table() : nullptr, path(key) + ".", file_, positions_);
    visit_sub(sub);
    sub.finish();
  }

  // Throws on the first key of the table that no visit call asked for.
  void finish() const;

  // Marks a key as handled by custom code (e.g. [[sweep.parameter]] arrays).
  const toml::node* take(std::string_view key);

  [[noreturn]] void fail(const toml::node& node, std::string_view key,
                         const std::string& reason) const;

  std::string path(std::string_view key) const { return prefix_ + std::string(key); }
  // Where an error on `node` (at key path `full_path`) points: the file position, or the
  // command-line override that set the key (study_overrides.h).
  SourcePosition where(const toml::node& node, const std::string& full_path) const;
  const std::string& file() const { return file_; }

 private:
  bool from_override(const std::string& full_path) const;
  static std::string did_you_mean_text(const std::string& word, const std::vector<std::string>& c);

  const toml::table* table_;
  std::string prefix_;
  std::string file_;
  PositionMap& positions_;
  std::vector<std::string> known_;
};

// Text of a TOML value as the user wrote it, for messages.
std::string node_text(const toml::node& node);

SourcePosition position_of(const toml::node& node);

}  // namespace buckle::study
