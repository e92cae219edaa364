#pragma once
/// @file
/// The one command-line helper of the executables: parse the flags, run, and
/// turn every failure into one line "NAME: error: ..." on stderr.
/// Exit codes: 0 success, 2 a bad flag or bad input, 1 anything else.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "lib/common/check.h"
#include "lib/controller/registry.h"
#include "lib/controller/unveil_task.h"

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

/// Runs `script` (next to the executable, in `exe_dir`) on `out` with Debian's
/// python3 (which has python3-matplotlib; a python3 earlier on PATH may not).
/// Returns 0, or 3 after one error line when the figures were not written.
inline int RunPlotScript(const char* name, const std::string& exe_dir, const std::string& script,
                         const std::string& out) {
  std::fflush(stdout);
  const std::string python =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string command = python + " '" + exe_dir + "/" + script + "' '" + out + "'";
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "%s: error: the figures were not written (%s failed); the CSV and JSON are complete\n",
                 name, command.c_str());
    return 3;
  }
  return 0;
}

/// The folder of the running executable.
inline std::string ExecutableDir() {
  return std::filesystem::canonical("/proc/self/exe").parent_path().string();
}

/// --controller NAME: which controller the servo task is (the registry's).
inline void AddControllerFlag(CLI::App& app, std::optional<std::string>* name) {
  app.add_option("--controller", *name, ControllerHelp() + " (docs/controllers.md; default " +
                                            UnveilTaskParams().controller + ")");
}

/// Sets the task's controller from --controller, if given: NAME, or
/// NAME-PART[-PART...], that controller with those parts off (the ablation).
inline void ApplyControllerFlag(const std::optional<std::string>& spec, UnveilTaskParams* params,
                                const char* flag = "--controller") {
  if (spec) ApplyControllerSpec(*spec, &params->controller, &params->own, flag);
}

/// For the executables without a simulated scene: a controller that scores
/// views of a scene cannot run.
inline void RequireScoredViews(const UnveilTaskParams& params, const char* where) {
  UNVEIL_THROW_UNLESS(!FindController(params.controller)->NeedsScene(params.own.at(params.controller)),
                      "--controller " << ControllerSpecOf(params.controller, params.own.at(params.controller)) << " renders its views from a simulated scene: not in "
                                      << where << " (use unveil-experiment or unveil-study --protocol vine)");
}

}  // namespace unveil
