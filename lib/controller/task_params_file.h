#pragma once
/// @file
/// UnveilTaskParams from a YAML file (data/params/*.yaml), validated on load.
///
/// The file is a flat map of the fields below; a field that is absent keeps
/// its value from `base`. Every error is one line naming the file, the line,
/// the field and the value:
///   "data/params/x.yaml:4: d_0 must be a finite number > 0, got -0.3"
///   "data/params/x.yaml:7: unknown field 'd0'"
///
/// Fields: d_c, d_0, k, k_p, k_o, roi_radius, max_linear_speed,
/// max_angular_speed, filter_pole (-.inf: no filter), control_period,
/// input_timeout, r_hat_floor_ratio, pivot_lever_ratio, vc2_reference,
/// vc2_threads; then every registered controller's own fields
/// (lib/controller/registry.h: plus_*, mts_*, nbv_*).

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "lib/controller/unveil_task.h"

namespace unveil {

/// Reads `path` over `base`; throws InputError on any bad input.
UnveilTaskParams LoadTaskParams(const std::string& path, const UnveilTaskParams& base);

/// Writes every field to `path` (the format LoadTaskParams reads).
void SaveTaskParams(const std::string& path, const UnveilTaskParams& params);

/// Every field as a JSON object (the file's names; ±inf spelled as every
/// table of unveil spells it: lib/common/field_table.h), for run records.
nlohmann::ordered_json TaskParamsJson(const UnveilTaskParams& params);

}  // namespace unveil
