#pragma once
// A temporary file or folder of this test process's own: two test runs on
// one machine (two checkouts, CI beside a developer) never share one.
#include <unistd.h>

#include <string>

#include <gtest/gtest.h>

namespace unveil {

/// TempDir()/STEM_<pid>EXTENSION, e.g. TempPath("unveil_loop_test", ".lcm").
inline std::string TempPath(const std::string& stem, const std::string& extension = "") {
  return ::testing::TempDir() + stem + "_" + std::to_string(::getpid()) + extension;
}

}  // namespace unveil
