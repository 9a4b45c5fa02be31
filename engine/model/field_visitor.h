#pragma once
// The field-list convention shared by every parameter struct: the same field list drives the
// TOML reader, the echo into results files and JSON, and the sweep-path registry
// (docs/ARCHITECTURE.md#conventions).
//
// A parameter struct exposes `template <class V> void visit(V& v)` and calls, for each field,
//   v.number(key, double&, unit, doc)        real value, SI unit string ("1" if dimensionless)
//   v.integer(key, int&, unit, doc)           integer value
//   v.flag(key, bool&, doc)                   boolean
//   v.choice(key, Enum&, {{"name", Enum::x}, ...}, doc)   enumeration spelled as a string
//   v.number_list(key, std::vector<double>&, unit, doc)   list of reals
//   v.table(key, [&](auto& sub) { member.visit(sub); })   nested table
// Visitors (TOML reader, HDF5/JSON echo, sweep-path registry) implement these members; keys
// are the snake_case study-file keys
// (docs/ARCHITECTURE.md#interfaces-that-scripts-and-tests-rely-on).

#include <initializer_list>
#include <string_view>
#include <utility>

namespace buckle {

template <class Enum>
using ChoiceList = std::initializer_list<std::pair<std::string_view, Enum>>;

template <class Enum>
std::string_view choice_name(Enum value, ChoiceList<Enum> choices) {
  for (const auto& [name, v] : choices)
    if (v == value) return name;
  return "?";
}

}  // namespace buckle
