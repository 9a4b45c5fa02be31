#pragma once
// Bad input in a study file: names the file, line:column, key and value (or, for a key given
// on the command line, the override: SourcePosition::source). The CLI prints what() and exits
// with code 2.

#include <stdexcept>
#include <string>
#include <utility>

namespace buckle::study {

struct SourcePosition {
  SourcePosition() = default;
  SourcePosition(int at_line, int at_column, std::string from = {})
      : line(at_line), column(at_column), source(std::move(from)) {}
  int line = 0;    // 1-based; 0 = not from the file (a default value)
  int column = 0;  // 1-based
  std::string source;  // non-empty: the value does not come from the file but from here
                       // (a command-line override, "--set key=value"); line and column are 0
};

class StudyFileError : public std::runtime_error {
 public:
  StudyFileError(const std::string& file, SourcePosition at, const std::string& key,
                 const std::string& value, const std::string& reason)
      : std::runtime_error(format(at.source.empty() ? file : at.source, at, key, value, reason)),
        file_(at.source.empty() ? file : at.source), at_(at), key_(key), value_(value), reason_(reason) {}

  const std::string& file() const { return file_; }
  SourcePosition position() const { return at_; }
  const std::string& key() const { return key_; }
  const std::string& value() const { return value_; }
  const std::string& reason() const { return reason_; }

 private:
  static std::string format(const std::string& file, SourcePosition at, const std::string& key,
                            const std::string& value, const std::string& reason) {
    std::string s;
    s.append(file);
    if (at.line > 0) {
      s.append(":").append(std::to_string(at.line));
      s.append(":").append(std::to_string(at.column));
    }
    s.append(": ");
    if (!key.empty()) {
      s.append(key);
      if (!value.empty()) s.append(" = ").append(value);
      s.append(": ");
    }
    s.append(reason);
    return s;
  }
  std::string file_;
  SourcePosition at_;
  std::string key_, value_, reason_;
};

}  // namespace buckle::study
