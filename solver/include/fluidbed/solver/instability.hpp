#pragma once
// A run that went unstable (a diverged contact, fluid field or coupling): the message names the
// quantity, the step and the place. Bad input before any step is std::invalid_argument instead;
// any other exception is a bug, not an outcome a test may expect.
#include <stdexcept>

namespace fluidbed {

class Instability : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace fluidbed
