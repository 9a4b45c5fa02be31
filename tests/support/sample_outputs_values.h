#pragma once
// The per-sample outputs (engine/io/sample_outputs.h) walked by the list, for the tests that
// show every output reaches every consumer (tests/io/sample_outputs_test.cc, tests/parallel):
// distinct_outputs() gives each output a value no other output and no default has, and
// output_values() spells every output of a row exactly (doubles as their bits).

#include <bit>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "engine/io/sample_outputs.h"

namespace buckle::test {

// Output k of the list gets: number 1000 (k + 1) + salt + 0.125; integer 100 (k + 1) + salt;
// choice a non-empty allowed value that moves with salt. Never the fill value.
template <class Outputs>
void set_distinct_outputs(Outputs& o, int salt) {
  struct Set {
    int salt;
    int k = 0;
    void number(const io::OutputInfo&, double& v) { v = 1000.0 * ++k + salt + 0.125; }
    void integer(const io::OutputInfo&, int& v) { v = 100 * ++k + salt; }
    void choice(const io::OutputInfo&, std::string& v, io::ChoiceValues values) {
      ++k;
      std::vector<std::string_view> named;
      for (std::string_view c : values)
        if (!c.empty()) named.emplace_back(c);
      v = std::string(named.at(static_cast<std::size_t>(k + salt) % named.size()));
    }
  };
  io::visit_sample_outputs(o, Set{salt});
}

template <class Outputs>
Outputs distinct_outputs(int salt) {
  Outputs o;
  set_distinct_outputs(o, salt);
  return o;
}

// The bits of v in hex: NaN payloads and -0 are told apart.
inline std::string bits_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(std::bit_cast<uint64_t>(v)));
  return text;
}

// (name, value) of every output in list order; numbers as bits_text.
inline std::vector<std::pair<std::string, std::string>> output_values(const io::SampleOutputs& o) {
  struct Spell {
    std::vector<std::pair<std::string, std::string>> out;
    void number(const io::OutputInfo& i, double v) { out.emplace_back(i.name, bits_text(v)); }
    void integer(const io::OutputInfo& i, int v) { out.emplace_back(i.name, std::to_string(v)); }
    void choice(const io::OutputInfo& i, const std::string& v, io::ChoiceValues) {
      std::string quoted = "'";  // appends: GCC 12 warns falsely (-Wrestrict) on "'" + std::string
      quoted += v;
      quoted += '\'';
      out.emplace_back(i.name, quoted);
    }
  } spell;
  io::visit_sample_outputs(o, spell);
  return spell.out;
}

}  // namespace buckle::test
