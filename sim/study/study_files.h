#pragma once
/// @file
/// A study's output folder: scenes.csv (one row per scene) and summary.json
/// (the summary, the units of both, and every parameter used), through the
/// one field-table writer.

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/study/scene_result.h"
#include "sim/study/study_config.h"
#include "sim/study/vine_study.h"

namespace unveil {

/// PATH: one row per scene (SceneResultFields()).
void WriteScenesCsv(const std::string& path, const std::vector<SceneResult>& results);
/// body_clearance.csv (BodyClearanceFields(): each scene's bodies), when
/// some result has the collision accounting; nothing otherwise.
void WriteBodyClearanceCsv(const std::string& path, const std::vector<SceneResult>& results);
/// Gives each result its rows of the body_clearance.csv at `path`, if the
/// file exists; throws InputError for a row whose seed is not a result's.
void ReadBodyClearanceCsv(const std::string& path, std::vector<SceneResult>* results);
/// The rows of a scenes.csv, as written (every number reads back exactly).
std::vector<SceneResult> ReadScenesCsv(const std::string& path);
/// PATH: the summary's members, "parameters" (given) and "units" (of the
/// summary and of scenes.csv's columns).
void WriteSummaryJson(const std::string& path, const StudySummary& summary,
                      const nlohmann::ordered_json& parameters);
/// The paper protocols' parameters: the protocol, its scenes and the task's.
nlohmann::ordered_json StudyParametersJson(const StudyConfig& config);
/// The vine protocols' parameters: the protocol, its leaves, the closed loop's.
nlohmann::ordered_json VineStudyParametersJson(const VineStudyConfig& config);

/// One of N slices of a study's scenes (`--shard K/N`, K from 1): the
/// contiguous scenes [floor(S·(K−1)/N), floor(S·K/N)) of its S.
struct StudyShard {
  int index{1};
  int count{1};
};
/// "K/N" with 1 ≤ K ≤ N; throws InputError naming --shard.
StudyShard ParseShard(const std::string& text);
/// The first scene and the number of scenes of `shard` in a study of `scenes`.
std::pair<int, int> ShardScenes(int scenes, const StudyShard& shard);
/// Adds "shard": {"index", "count", "scenes" (the whole study's)} to a
/// shard's parameters (the whole study's otherwise: its first seed).
void MarkShard(const StudyShard& shard, int scenes, nlohmann::ordered_json* parameters);

/// The parts of a study put back together (`--merge DIR...`).
struct MergedStudy {
  std::vector<SceneResult> results;   ///< in seed order
  nlohmann::ordered_json parameters;  ///< the whole study's (no "shard")
  /// The parts' wall and controller times added (the longest decision:
  /// their longest).
  StudyTiming timing;
};
/// Reads DIR/summary.json and DIR/scenes.csv of each part and checks that
/// they are the N shards of one study, each once: the same parameters (but
/// "threads", which cannot change a result), and together every seed of
/// it. Throws InputError naming the part and what is wrong.
MergedStudy MergeStudyParts(const std::vector<std::string>& dirs);

/// One cell of a comparison (`unveil-study --compare`): a controller on a
/// protocol, and its study's summary.
struct ComparisonRow {
  std::string protocol;
  std::string controller;
  StudySummary summary;
};
/// comparison.csv's columns (numbers to 4 significant digits; each study's
/// summary.json has them exactly): protocol, controller, scenes, success_rate,
/// final_visible_mean, scenes_unveiled, time_to_unveil_mean_s (s), duration_mean_s (s),
/// unsettled, path_length_mean (m), max_roll_change (rad), nearest_obstacle
/// (m), collision_runs, collision_run_share, leaf_contact_runs,
/// leaf_contact_run_share, self_collision_runs, max_penetration (m),
/// clearance_rigid, clearance_ooi (m), compute_step_mean_ms, compute_frame_mean_ms, compute_frame_max_ms
/// (ms), wall_time_s (s).
const FieldTable<ComparisonRow>& ComparisonFields();
/// DIR/comparison.csv and DIR/comparison.md (the same table in Markdown).
void WriteComparison(const std::string& dir, const std::vector<ComparisonRow>& rows);

}  // namespace unveil
