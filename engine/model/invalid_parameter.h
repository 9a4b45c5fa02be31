#pragma once
// The error every parameter check throws: names the offending field (its study-file path where
// known) and the value, so that the CLI can report file, line, key and value (exit code 2).

#include <stdexcept>
#include <string>

namespace buckle {

class InvalidParameter : public std::runtime_error {
 public:
  InvalidParameter(std::string field, std::string value, const std::string& reason)
      : std::runtime_error(field + " = " + value + ": " + reason),
        field_(std::move(field)),
        value_(std::move(value)),
        reason_(reason) {}

  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string field_;
  std::string value_;
  std::string reason_;
};

// Formats a double for messages the way a user typed it (shortest round-trip form).
std::string format_value(double value);

}  // namespace buckle
