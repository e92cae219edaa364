#pragma once
/// @file
/// The safety filter as the programs offer it: the flags --safety on|off
/// (default kSafetyByDefault) and --safety-unknown free|blind (SafetyParams'
/// default), their help text, and the filter's parameters as a run's record
/// writes them. unveil-experiment, unveil-study and unveil-servo all read
/// them from here.

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "lib/safety/safety_filter.h"

namespace unveil {

inline constexpr bool kSafetyByDefault = false;

/// The filter's parameters the flags ask for, or none with it off; throws
/// InputError naming the flag.
std::optional<SafetyParams> SafetyFromFlags(const std::optional<std::string>& safety,
                                            const std::optional<std::string>& unknown);
std::string SafetyFlagHelp();
std::string SafetyUnknownFlagHelp();

/// The parameters a run record shows (those the programs do not take from
/// the task and the camera), or "off".
nlohmann::ordered_json SafetyParamsJson(const std::optional<SafetyParams>& params);

}  // namespace unveil
