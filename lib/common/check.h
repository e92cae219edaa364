#pragma once
/// @file
/// A throwing precondition check that prints the failed condition and the
/// caller's message (which names the field and its value), in the spirit of
/// Drake's DRAKE_THROW_UNLESS.

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace unveil {

namespace internal {
/// `text` with its control characters written as escapes (\n, \r, \t,
/// \xHH), so that a message quoting a file's bytes stays one line (fuzzing
/// found YAML and number errors that quoted a newline of the file).
inline std::string OneLine(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 0xf];
    } else {
      out += c;
    }
  }
  return out;
}
}  // namespace internal

/// Thrown for invalid input: a bad parameter, a malformed file, a bad flag.
/// Its what() is one line: the message, which names the file, the field and
/// the offending value, then the check that failed:
///   "vine.yaml:24: roi: radius must be > 0, got -1 [check failed: roi.radius > 0.0]"
/// message() is the first part alone. Control characters in either part
/// (a newline quoted from a file) are escaped: what() is always one line.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message, const std::string& check = "")
      : std::runtime_error(internal::OneLine(check.empty() ? message : message + " [check failed: " + check + "]")),
        message_(internal::OneLine(message)), check_(check) {}
  const std::string& message() const { return message_; }
  /// The condition that failed, as written in the code ("" when none).
  const std::string& check() const { return check_; }

 private:
  std::string message_, check_;
};

/// The choices an error message offers: "a, b or c" (each word between
/// `quote`s).
inline std::string ListOfChoices(const std::vector<std::string>& words, const std::string& quote = "") {
  std::string list;
  for (std::size_t i = 0; i < words.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + quote + words[i] + quote;
  }
  return list;
}

/// Throws `e` again with `context` before its message ("file:line: "),
/// keeping its check.
[[noreturn]] inline void RethrowWithContext(const InputError& e, const std::string& context,
                                           const std::string& message) {
  throw InputError(context + message, e.check());
}
[[noreturn]] inline void RethrowWithContext(const InputError& e, const std::string& context) {
  RethrowWithContext(e, context, e.message());
}

namespace internal {
[[noreturn]] inline void ThrowInputError(const std::string& message, const char* condition) {
  // UNVEIL_THROW_UNLESS(false, ...) states a refusal: there is no condition to print.
  throw InputError(message, std::string(condition) == "false" ? std::string() : std::string(condition));
}
}  // namespace internal

}  // namespace unveil

/// Throws unveil::InputError with the streamed message and the failed
/// condition unless `condition` holds. Usage:
///   UNVEIL_THROW_UNLESS(d_0 > 0, "d_0 must be > 0, got " << d_0);
#define UNVEIL_THROW_UNLESS(condition, message)                              \
  do {                                                                       \
    if (!(condition)) {                                                      \
      std::ostringstream unveil_check_stream_;                               \
      unveil_check_stream_ << message;                                       \
      ::unveil::internal::ThrowInputError(unveil_check_stream_.str(), #condition); \
    }                                                                        \
  } while (false)
