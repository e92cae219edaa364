#pragma once
/// @file
/// The one command-line helper of the executables: parse the flags, run, and
/// turn every failure into one line "NAME: error: ..." on stderr.
/// Exit codes: 0 success, 2 a bad flag or bad input, 1 anything else.

#include <cstdio>
#include <exception>
#include <functional>

#include <CLI/CLI.hpp>

#include "lib/common/check.h"

namespace unveil {

inline int RunCli(const char* name, CLI::App& app, int argc, char** argv,
                  const std::function<int()>& run) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s\n", name, e.what());
    return 2;
  }
  try {
    return run();
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: error: %s\n", name, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name, e.what());
    return 1;
  }
}

}  // namespace unveil
