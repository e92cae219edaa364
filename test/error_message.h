#pragma once
// The message of the InputError `f` throws, or "no error": what the tests of
// bad input compare with the one line they expect.
#include <functional>
#include <string>

#include "lib/common/check.h"

namespace unveil {

inline std::string ErrorMessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.message();
  }
  return "no error";
}

}  // namespace unveil
