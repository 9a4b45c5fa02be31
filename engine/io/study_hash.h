#pragma once
// SHA-256 of the study text (root attribute study_hash): resume and merge refuse files whose
// study differs. FIPS 180-4 via OpenSSL's EVP interface (Debian: libssl-dev).

#include <string>
#include <string_view>

namespace buckle::io {

// Lower-case hex digest (64 characters) of the bytes of `text`.
std::string sha256_hex(std::string_view text);

}  // namespace buckle::io
