#pragma once
// What every fuzz target shares: the input as a file of the process's own
// (the parsers read paths, as the programs do), and the contract a parser
// keeps with bad input: an InputError of one line that names the file, and
// no other exception, crash or sanitizer finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "lib/common/check.h"

namespace unveil::fuzz {

/// $TMPDIR (else /tmp)/unveil_fuzz_<pid>_<name>: one per process and input slot.
inline std::string InputPath(const std::string& name) {
  const char* tmp = std::getenv("TMPDIR");
  return std::string(tmp && *tmp ? tmp : "/tmp") + "/unveil_fuzz_" + std::to_string(::getpid()) + "_" + name;
}

/// Writes `size` bytes to InputPath(name) and returns the path.
inline std::string WriteInput(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = InputPath(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

/// The input cut at each kSeparator line: the parts of a multi-file input
/// (an RGB-D frame: colour PNG, depth PNG, intrinsics YAML). Missing parts
/// are empty.
inline constexpr char kSeparator[] = "\n--unveil-fuzz-next-file--\n";
inline std::vector<std::string> SplitInput(const std::uint8_t* data, std::size_t size, std::size_t parts) {
  const std::string all(reinterpret_cast<const char*>(data), size);
  const std::string separator(kSeparator);
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (out.size() + 1 < parts) {
    const std::size_t end = all.find(separator, begin);
    if (end == std::string::npos) break;
    out.push_back(all.substr(begin, end - begin));
    begin = end + separator.size();
  }
  out.push_back(begin <= all.size() ? all.substr(begin) : std::string());
  out.resize(parts);
  return out;
}

/// Aborts (a finding) unless `e` is one line that names `path`.
inline void CheckRefusal(const InputError& e, const std::string& path) {
  const std::string what = e.what();
  if (what.find('\n') != std::string::npos || what.find(path) == std::string::npos) {
    std::fprintf(stderr, "fuzz: the refusal of %s is not one line naming the file: %s\n", path.c_str(), what.c_str());
    std::abort();
  }
}

/// Runs `parse` on the file `path`: any outcome but success or a proper
/// InputError is a finding (other exceptions escape to libFuzzer).
template <typename Parse>
void ParseFile(const std::string& path, Parse parse) {
  try {
    parse(path);
  } catch (const InputError& e) {
    CheckRefusal(e, path);
  }
}

}  // namespace unveil::fuzz
