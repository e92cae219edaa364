#pragma once
/// @file
/// A study's output folder: scenes.csv (one row per scene) and summary.json
/// (the summary, the units of both, and every parameter used), through the
/// one field-table writer.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/scene_result.h"
#include "sim/study_config.h"

namespace unveil {

/// PATH: one row per scene (SceneResultFields()).
void WriteScenesCsv(const std::string& path, const std::vector<SceneResult>& results);
/// PATH: the summary's members, "parameters" (given) and "units" (of the
/// summary and of scenes.csv's columns).
void WriteSummaryJson(const std::string& path, const StudySummary& summary,
                      const nlohmann::ordered_json& parameters);
/// The paper protocols' parameters: the protocol, its scenes and the task's.
nlohmann::ordered_json StudyParametersJson(const StudyConfig& config);

}  // namespace unveil
