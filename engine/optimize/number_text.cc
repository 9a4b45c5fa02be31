#include "engine/optimize/number_text.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace buckle::study {
namespace {

std::string chars(double x, std::chars_format format) {
  char buffer[64];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, x, format);
  if (r.ec != std::errc()) throw std::logic_error("std::to_chars failed");
  return std::string(buffer, r.ptr);
}

// "1.25e+12" -> "1.25e12", "1e-05" -> "1e-5".
std::string tidy_exponent(const std::string& s) {
  const std::size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
  std::string sign;
  if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) {
    if (exponent[0] == '-') sign = "-";
    exponent.erase(0, 1);
  }
  const std::size_t digit = exponent.find_first_not_of('0');
  exponent = digit == std::string::npos ? "0" : exponent.substr(digit);
  return mantissa + "e" + sign + exponent;
}

}  // namespace

std::string number_text(double x, bool as_float) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  const double a = std::fabs(x);
  if (a == 0 || (a >= 0.01 && a < 1e5)) {
    std::string s = chars(x, std::chars_format::fixed);  // shortest round-trip digits
    if (as_float && s.find('.') == std::string::npos) s += ".0";
    return s;
  }
  return tidy_exponent(chars(x, std::chars_format::scientific));
}

}  // namespace buckle::study
