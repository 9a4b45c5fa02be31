#pragma once
// A controller design that cannot be used (CARE failure, singular modal filter, a law the
// realisation cannot represent): the message says why. A sample that meets one is recorded as
// failed with that message.

#include <stdexcept>

namespace buckle::control {

class DesignFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace buckle::control
