#pragma once
// errorOf<E>(f): the what() of the E that f throws, "" when f returns.
// For tests that check an error message names the file, key or value at
// fault. Exceptions other than E propagate (the test fails on them).
#include <string>
#include <utility>

namespace stickies::test {

template <class E, class F>
std::string errorOf(F&& f) {
  try {
    std::forward<F>(f)();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

}  // namespace stickies::test
