#include "engine/study/study_overrides.h"

#include <string_view>

namespace buckle::study {
namespace {

[[noreturn]] void refuse(const std::string& argument, const std::string& key, const std::string& reason) {
  throw StudyFileError("", {0, 0, override_source(argument)}, key, "", reason);
}

// A TOML basic string holding `text` (for a value given as a bare word).
std::string quoted(std::string_view text) {
  std::string q = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

toml::table parse_argument(const std::string& argument) {
  const auto eq = argument.find('=');
  if (eq == std::string::npos || eq == 0)
    refuse(argument, "", "must be key=value, e.g. --set model.support_A.k_r_y=200");
  try {
    return toml::parse(argument, std::string("--set"));
  } catch (const toml::parse_error&) {
  }
  // Not TOML: the value as a string (--set study.name=trial); a bad key still fails here.
  const std::string as_string = argument.substr(0, eq) + "=" + quoted(argument.substr(eq + 1));
  try {
    return toml::parse(as_string, std::string("--set"));
  } catch (const toml::parse_error& e) {
    refuse(argument, "", "must be key=value with a dotted study key (TOML: " + std::string(e.description()) + ")");
  }
}

// Copies every leaf of `from` (a table of the override) into `into`, creating tables on the way.
void merge(const toml::table& from, toml::table& into, const std::string& prefix, const std::string& argument,
           PositionMap& positions) {
  for (auto&& [k, node] : from) {
    const std::string key(k.str());
    const std::string path = prefix + key;
    if (const toml::table* sub = node.as_table()) {
      toml::node* existing = into.get(key);
      if (!existing) {  // a table the study does not have: errors in it point at the override
        existing = &into.insert_or_assign(key, toml::table{}).first->second;
        positions[path] = {0, 0, override_source(argument)};
      }
      if (existing->is_array_of_tables())
        refuse(argument, path, "is an array of tables ([[" + path + "]]): --set cannot reach inside it; edit the file");
      if (!existing->is_table()) refuse(argument, path, "is a value in the study, not a table");
      merge(*sub, *existing->as_table(), path + ".", argument, positions);
    } else {
      into.insert_or_assign(key, node);
      positions[path] = {0, 0, override_source(argument)};
    }
  }
}

void collect(const toml::table& from, const std::string& prefix, std::vector<OverriddenKey>& out) {
  for (auto&& [k, node] : from) {
    const std::string path = prefix + std::string(k.str());
    if (const toml::table* sub = node.as_table()) {
      collect(*sub, path + ".", out);
      continue;
    }
    std::erase_if(out, [&](const OverriddenKey& o) { return o.path == path; });
    out.push_back({path, node_text(node)});
  }
}

}  // namespace

std::vector<OverriddenKey> overridden_keys(const std::vector<std::string>& arguments) {
  std::vector<OverriddenKey> out;
  for (const std::string& argument : arguments) collect(parse_argument(argument), "", out);
  return out;
}

std::string override_source(const std::string& argument) { return "--set " + argument; }

void apply_overrides(toml::table& root, const std::vector<std::string>& arguments, PositionMap& positions) {
  for (const std::string& argument : arguments) merge(parse_argument(argument), root, "", argument, positions);
}

}  // namespace buckle::study
