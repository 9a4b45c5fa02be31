// Tests of engine/optimize/number_text: the exact text of chosen doubles (notation switch at
// 0.01 and 1e5, exponent without "+" and leading zeros, ".0" for TOML floats), and that the text
// of many doubles reads back as the same double (std::strtod, bit for bit) and as a TOML float.

#include "engine/optimize/number_text.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>
#include <toml++/toml.h>

namespace buckle::study {
namespace {

TEST(NumberText, ChosenValuesReadAsWritten) {
  EXPECT_EQ(number_text(1e14), "1e14");
  EXPECT_EQ(number_text(1e14, true), "1e14");
  EXPECT_EQ(number_text(1.25e12), "1.25e12");
  EXPECT_EQ(number_text(14985490547802.973), "1.4985490547802973e13");
  EXPECT_EQ(number_text(0.001), "1e-3");
  EXPECT_EQ(number_text(1e-4), "1e-4");
  EXPECT_EQ(number_text(-2.5e-7), "-2.5e-7");
  EXPECT_EQ(number_text(0.05), "0.05");
  EXPECT_EQ(number_text(0.01), "0.01");
  EXPECT_EQ(number_text(0.00999), "9.99e-3");
  EXPECT_EQ(number_text(187.25), "187.25");
  EXPECT_EQ(number_text(242.99547374533108), "242.99547374533108");
  EXPECT_EQ(number_text(99999.5), "99999.5");
  EXPECT_EQ(number_text(1e5), "1e5");
  EXPECT_EQ(number_text(123456.0), "1.23456e5");
  EXPECT_EQ(number_text(200.0), "200");
  EXPECT_EQ(number_text(200.0, true), "200.0");
  EXPECT_EQ(number_text(-3.0, true), "-3.0");
  EXPECT_EQ(number_text(0.0), "0");
  EXPECT_EQ(number_text(0.0, true), "0.0");
  EXPECT_EQ(number_text(INFINITY), "inf");
  EXPECT_EQ(number_text(-INFINITY), "-inf");
  EXPECT_EQ(number_text(NAN), "nan");
  EXPECT_EQ(number_text(1e300), "1e300");
  EXPECT_EQ(number_text(5e-324), "5e-324");  // the smallest subnormal
}

TEST(NumberText, EveryTextReadsBackAsTheSameDouble) {
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<uint64_t> any_bits;
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    // Random bit patterns (every exponent) and values spread over the decades that studies use.
    double x = std::bit_cast<double>(any_bits(rng));
    if (i % 2) x = std::pow(10.0, std::uniform_real_distribution<double>(-8, 20)(rng));
    if (!std::isfinite(x)) continue;
    const std::string plain = number_text(x), toml_float = number_text(x, true);
    EXPECT_EQ(std::bit_cast<uint64_t>(std::strtod(plain.c_str(), nullptr)), std::bit_cast<uint64_t>(x)) << plain;
    const toml::table t = toml::parse("x = " + toml_float);
    ASSERT_TRUE(t["x"].is_floating_point()) << toml_float;
    EXPECT_EQ(std::bit_cast<uint64_t>(*t["x"].value<double>()), std::bit_cast<uint64_t>(x)) << toml_float;
    ++checked;
  }
  EXPECT_GT(checked, 15000);
}

}  // namespace
}  // namespace buckle::study
