#pragma once
/// @file
/// The safety filter's flags (lib/safety/safety_flags.h) on a program's
/// command line: --safety, --safety-unknown, --safety-start-clearance,
/// --safety-margin and --safety-influence, their help from the one place
/// that owns each default.

#include <string>

#include <CLI/CLI.hpp>

#include "lib/safety/safety_flags.h"

namespace unveil {

/// `safety_help` is the program's --safety help (SafetyFlagHelp with its
/// default and what it adds).
inline void AddSafetyFlags(CLI::App& app, SafetyFlags* flags, const std::string& safety_help) {
  app.add_option("--safety", flags->safety, safety_help);
  app.add_option("--safety-unknown", flags->unknown, SafetyUnknownFlagHelp());
  app.add_option("--safety-start-clearance", flags->start_clearance, SafetyStartClearanceFlagHelp());
  app.add_option("--safety-margin", flags->margin, SafetyMarginFlagHelp());
  app.add_option("--safety-influence", flags->influence, SafetyInfluenceFlagHelp());
}

}  // namespace unveil
