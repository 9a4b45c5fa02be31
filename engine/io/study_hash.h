#pragma once
// SHA-256 of the study (root attribute study_hash): resume and merge refuse files whose study
// differs. FIPS 180-4 via OpenSSL's EVP interface (Debian: libssl-dev).

#include <string>
#include <string_view>
#include <vector>

namespace buckle::io {

// Lower-case hex digest (64 characters) of the bytes of `text`.
std::string sha256_hex(std::string_view text);

// The study hash of a study text and its command-line overrides (study/study_overrides.h):
// without overrides sha256_hex(text); with them, the SHA-256 of the text followed by each
// override, each preceded by a NUL byte (text NUL override_1 NUL override_2 ...).
std::string study_hash(std::string_view text, const std::vector<std::string>& overrides);

// The stored form of the overrides (/study_overrides): one per line ("" for none), and back.
std::string overrides_line_text(const std::vector<std::string>& overrides);
std::vector<std::string> overrides_from_line_text(const std::string& text);

}  // namespace buckle::io
