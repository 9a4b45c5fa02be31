#include "engine/model/invalid_parameter.h"

#include <charconv>
#include <array>

namespace buckle {

std::string format_value(double value) {
  std::array<char, 64> buffer{};
  auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  if (ec != std::errc()) return "?";
  return std::string(buffer.data(), end);
}

}  // namespace buckle
