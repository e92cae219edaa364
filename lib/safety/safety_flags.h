#pragma once
/// @file
/// The safety filter as the programs offer it: the flags --safety on|off
/// (each program's default below), --safety-unknown free|blind|unseen,
/// --safety-start-clearance, --safety-margin and --safety-influence
/// (SafetyParams' defaults), their help text, and the filter's parameters
/// as a run's record writes them. unveil-experiment, unveil-study,
/// unveil-servo and unveil-replay all read them from here
/// (app/safety_cli.h registers them).

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "lib/robot/robot_cell.h"
#include "lib/safety/safety_filter.h"

namespace unveil {

/// Whether the filter is on when --safety is not given. On where the servo
/// drives an arm: unveil-servo, and unveil-replay on an LCM log, so that a
/// log replays to the twists the servo published with its own default. Off
/// in the simulated experiment and the studies, whose figures are the
/// controllers' own (docs/collisions.md measures them with the filter).
inline constexpr bool kServoSafetyByDefault = true;
inline constexpr bool kSimulationSafetyByDefault = false;

/// The safety flags as given (none given: each is empty).
struct SafetyFlags {
  std::optional<std::string> safety;       ///< --safety
  std::optional<std::string> unknown;      ///< --safety-unknown
  std::optional<double> start_clearance;   ///< --safety-start-clearance
  std::optional<double> margin;            ///< --safety-margin
  std::optional<double> influence;         ///< --safety-influence
  bool any() const { return safety || unknown || start_clearance || margin || influence; }
};

/// The filter's parameters the flags ask for, or none with it off (on_by_default
/// where --safety is not given); throws InputError naming the flag.
std::optional<SafetyParams> SafetyFromFlags(const SafetyFlags& flags, bool on_by_default);
/// "on|off: ... (default on|off<qualifier>)".
std::string SafetyFlagHelp(bool on_by_default, const std::string& qualifier = "");
std::string SafetyUnknownFlagHelp();
std::string SafetyStartClearanceFlagHelp();
std::string SafetyMarginFlagHelp();
std::string SafetyInfluenceFlagHelp();

/// The arm the filter guards, from a scene or cell file (LoadRobotCellFile);
/// a file without a robot map (an ROI file) gets an InputError that says
/// the filter needs one and that --safety off runs without it.
RobotCell LoadSafetyCell(const std::string& path);

/// The parameters a run record shows (those the programs do not take from
/// the task and the camera), or "off".
nlohmann::ordered_json SafetyParamsJson(const std::optional<SafetyParams>& params);

}  // namespace unveil
