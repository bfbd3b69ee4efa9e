#include "support/clock.h"

#include <cerrno>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace stickies::support {

int64_t injectedClockOffsetUs() {
  const char* v = std::getenv("STICKIES_CLOCK_OFFSET_US");
  if (!v || !*v) return 0;
  char* end = nullptr;
  errno = 0;
  const long long us = std::strtoll(v, &end, 10);
  if (errno != 0 || *end != '\0')
    throw std::runtime_error(std::string("STICKIES_CLOCK_OFFSET_US: expected an integer (us), got '") + v + "'");
  return static_cast<int64_t>(us);
}

}  // namespace stickies::support
