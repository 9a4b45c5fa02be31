#include "engine/io/results_schema.h"

#include <algorithm>
#include <stdexcept>

#include "results_schema_text.h"

namespace buckle::io {

Dtype parse_dtype(const std::string& name) {
  if (name == "float64") return {DtypeKind::float64, 0};
  if (name == "int64") return {DtypeKind::int64, 0};
  if (name == "uint64") return {DtypeKind::uint64, 0};
  if (name == "int32") return {DtypeKind::int32, 0};
  if (name == "uint8") return {DtypeKind::uint8, 0};
  if (name == "string") return {DtypeKind::string, 0};
  if (name.size() > 6 && name.compare(0, 6, "string") == 0 &&
      std::all_of(name.begin() + 6, name.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    const std::size_t n = std::stoul(name.substr(6));
    if (n > 0) return {DtypeKind::string, n};
  }
  throw std::invalid_argument("unknown schema dtype '" + name + "'");
}

bool is_literal_extent(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

namespace {

std::vector<std::string> string_list(const nlohmann::json& j, const char* key) {
  std::vector<std::string> out;
  if (!j.contains(key)) return out;
  for (const auto& e : j.at(key)) out.push_back(e.get<std::string>());
  return out;
}

SchemaAttribute parse_attribute(const nlohmann::json& j) {
  SchemaAttribute a;
  a.name = j.at("name").get<std::string>();
  a.dtype = j.at("dtype").get<std::string>();
  parse_dtype(a.dtype);
  a.description = j.at("description").get<std::string>();
  if (j.contains("value")) a.value = j.at("value");
  if (j.contains("fill")) a.fill = j.at("fill");
  a.enum_values = string_list(j, "enum");
  a.dimension = j.value("dimension", "");
  return a;
}

SchemaObject parse_object(const nlohmann::json& j) {
  SchemaObject o;
  o.path = j.at("path").get<std::string>();
  const std::string kind = j.at("kind").get<std::string>();
  if (kind != "group" && kind != "dataset")
    throw std::invalid_argument(o.path + ": kind must be group or dataset, not " + kind);
  o.is_group = kind == "group";
  o.optional = j.value("optional", false);
  o.repeat = j.value("repeat", "");
  o.description = j.at("description").get<std::string>();
  if (j.contains("attributes"))
    for (const auto& a : j.at("attributes")) o.attributes.push_back(parse_attribute(a));
  if (!o.is_group) {
    o.dtype = j.at("dtype").get<std::string>();
    parse_dtype(o.dtype);
    for (const auto& e : j.at("shape"))
      o.shape.push_back(e.is_number_integer() ? std::to_string(e.get<int64_t>()) : e.get<std::string>());
    o.has_units = j.contains("units");
    if (o.has_units) o.units = j.at("units").get<std::string>();
    if (j.contains("fill")) o.fill = j.at("fill");
    o.enum_values = string_list(j, "enum");
    o.written = j.at("written").get<std::string>();
    o.finite_if_ok = string_list(j, "finite_if_ok");
    if (!o.finite_if_ok.empty() && (o.dtype != "float64" || o.written != "row"))
      throw std::invalid_argument(o.path + ": finite_if_ok needs a float64 dataset written per row");
  }
  return o;
}

ResultsSchema parse_schema(std::string_view text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  ResultsSchema s;
  s.name = j.at("schema_name").get<std::string>();
  s.version = j.at("schema_version").get<int64_t>();
  for (const auto& [name, _] : j.at("dimensions").items()) s.dimensions.push_back(name);
  for (const auto& o : j.at("objects")) s.objects.push_back(parse_object(o));
  // Objects below a repeated group repeat with it.
  for (auto& o : s.objects) {
    if (o.path.find("{slot}") == std::string::npos || !o.repeat.empty()) continue;
    for (const auto& parent : s.objects)
      if (!parent.repeat.empty() && o.path.compare(0, parent.path.size() + 1, parent.path + "/") == 0)
        o.repeat = parent.repeat;
    if (o.repeat.empty()) throw std::invalid_argument(o.path + ": {slot} outside a repeated group");
  }
  // Every symbolic extent must be a declared dimension.
  for (const auto& o : s.objects) {
    auto declared = [&](const std::string& d) {
      return std::find(s.dimensions.begin(), s.dimensions.end(), d) != s.dimensions.end();
    };
    for (const auto& e : o.shape)
      if (!is_literal_extent(e) && !declared(e))
        throw std::invalid_argument(o.path + ": undeclared dimension '" + e + "'");
    if (!o.repeat.empty() && !declared(o.repeat))
      throw std::invalid_argument(o.path + ": undeclared repeat dimension '" + o.repeat + "'");
  }
  return s;
}

}  // namespace

const SchemaObject& ResultsSchema::find(const std::string& path) const {
  for (const auto& o : objects)
    if (o.path == path) return o;
  throw std::out_of_range("results schema has no object " + path);
}

bool readable_results_version(int64_t version) {
  return version >= kOldestResultsVersion && version <= kCurrentResultsVersion;
}

std::string_view results_schema_text(int64_t version) {
  switch (version) {
    case 1: return generated::kResultsSchemaV1;
    case 2: return generated::kResultsSchemaV2;
    default: throw std::out_of_range("no results schema version " + std::to_string(version));
  }
}

const ResultsSchema& results_schema(int64_t version) {
  auto parsed = [](int64_t v) {
    try {
      ResultsSchema s = parse_schema(results_schema_text(v));
      if (s.version != v) throw std::invalid_argument("schema_version is " + std::to_string(s.version));
      return s;
    } catch (const std::exception& e) {
      throw std::logic_error("embedded results schema v" + std::to_string(v) + " is malformed: " + e.what());
    }
  };
  static const ResultsSchema v1 = parsed(1), v2 = parsed(2);
  switch (version) {
    case 1: return v1;
    case 2: return v2;
    default: throw std::out_of_range("no results schema version " + std::to_string(version));
  }
}

std::string slot_name(int64_t slot, int64_t n_slots) {
  std::size_t width = 3;
  const std::size_t digits = std::to_string(std::max<int64_t>(n_slots - 1, 0)).size();
  width = std::max(width, digits);
  std::string s = std::to_string(slot);
  if (s.size() < width) s.insert(0, width - s.size(), '0');
  return s;
}

std::string expand_slot(const std::string& path, const std::string& slot) {
  const std::string key = "{slot}";
  const std::size_t at = path.find(key);
  if (at == std::string::npos) return path;
  return path.substr(0, at) + slot + path.substr(at + key.size());
}

}  // namespace buckle::io
