#pragma once
/// @file
/// A throwing precondition check that prints the failed condition and the
/// caller's message, in the spirit of Drake's DRAKE_THROW_UNLESS.

#include <sstream>
#include <stdexcept>
#include <string>

namespace unveil {

/// Thrown for invalid input: a bad parameter, a malformed file, a bad flag.
/// Its what() is one line that names the field and the offending value.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace internal {
[[noreturn]] inline void ThrowInputError(const std::string& message) {
  throw InputError(message);
}
}  // namespace internal

}  // namespace unveil

/// Throws unveil::InputError with the streamed message unless `condition`
/// holds. Usage:
///   UNVEIL_THROW_UNLESS(d_0 > 0, "d_0 must be > 0, got " << d_0);
#define UNVEIL_THROW_UNLESS(condition, message)                    \
  do {                                                             \
    if (!(condition)) {                                            \
      std::ostringstream unveil_check_stream_;                     \
      unveil_check_stream_ << message;                             \
      ::unveil::internal::ThrowInputError(unveil_check_stream_.str()); \
    }                                                              \
  } while (false)
