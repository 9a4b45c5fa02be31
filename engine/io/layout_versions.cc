#include "engine/io/layout_versions.h"

namespace buckle::io {
namespace {
constexpr const char* kLimitReachedV1 = "failed_deflection";
constexpr const char* kLimitReached = "deflection_limit_reached";
}  // namespace

std::string ramp_outcome_from_file(int64_t version, const std::string& stored) {
  return version == 1 && stored == kLimitReachedV1 ? kLimitReached : stored;
}

std::string ramp_outcome_for_file(int64_t version, const std::string& current) {
  return version == 1 && current == kLimitReached ? kLimitReachedV1 : current;
}

}  // namespace buckle::io
