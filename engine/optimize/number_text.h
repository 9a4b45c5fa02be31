#pragma once
// A double as short decimal text for people and for TOML (the best study file, the stop
// reason): the shortest digits that read back as the same double (std::to_chars), in fixed
// notation for 0.01 <= |x| < 1e5 and in scientific notation otherwise, the exponent without
// "+" and leading zeros:
//   1e14 -> "1e14", 1.25e12 -> "1.25e12", 0.001 -> "1e-3", 187.25 -> "187.25", 0.05 -> "0.05".
// as_float = true (TOML floats) appends ".0" to a fixed-notation integer ("200" -> "200.0"),
// so that TOML reads a float, not an integer; 0 is "0.0". Non-finite values: "inf", "-inf",
// "nan" (TOML's spellings).

#include <string>

namespace buckle::study {

std::string number_text(double x, bool as_float = false);

}  // namespace buckle::study
