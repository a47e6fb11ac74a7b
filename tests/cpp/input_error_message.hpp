#pragma once
// The message of the InputError that `make` throws, or "no throw": for tests that check a
// bad input is refused by a message naming it.
#include <functional>
#include <string>

#include "elastoslide/error.hpp"

namespace elastoslide::testing {

inline std::string input_error_message(const std::function<void()>& make) {
  try {
    make();
  } catch (const InputError& error) {
    return error.what();
  }
  return "no throw";
}

}  // namespace elastoslide::testing
