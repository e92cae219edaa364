#pragma once
/// @file
/// The outcome of one study scene (a row of scenes.csv) and of a whole study
/// (summary.json), with their field tables: the same writer and spellings
/// as every other table (lib/common/field_table.h).

#include <array>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "lib/common/field_table.h"
#include "lib/loop/servo_loop.h"

namespace unveil {

/// The outcome of one scene.
struct SceneResult {
  std::uint64_t seed{0};
  double initial_visible{0.0};  ///< fraction of OOI samples visible at t = 0
  double final_visible{0.0};    ///< ... at the end
  double duration{0.0};         ///< s; t_max when not settled
  bool settled{false};
  /// The protocol's judgement of the final view: the paper's protocols,
  /// every OOI sample visible (paper_study.cc); the vine families, the OOI
  /// pixels seen at least success_ratio (0.95) of those the same view shows
  /// with nothing in front (vine_study.cc).
  bool success{false};
  double min_r_hat{0.0};        ///< smallest r̂ over the run (m), +∞ if none
  double final_distance_roi{0.0};  ///< ‖p_r‖ at the end (m)
  double final_theta{0.0};         ///< θ at the end (rad)
  double max_linear_speed{0.0};    ///< largest ‖v‖ commanded (m/s)
  double max_angular_speed{0.0};   ///< largest ‖ω‖ commanded (rad/s)
  int saturated_steps{0};          ///< control steps where a velocity limit acted
  int steps{0};                    ///< control steps run
  double path_length{0.0};         ///< camera path (m)
  double max_roll_change{0.0};     ///< largest roll from the start (rad)
  double nearest_obstacle{0.0};    ///< nearest obstacle point seen (m), +∞ if none
  /// When the protocol's success criterion first held (s); none if never.
  std::optional<double> time_to_unveil;
  int frames{0};                   ///< clouds given to the controller
  /// The collision accounting (lib/loop/contact.h; none where the run has
  /// none, as the free camera's), and the steps with a joint held at its
  /// limit (none without an arm).
  std::optional<CollisionSummary> collisions;
  std::optional<long long> joint_limit_steps;
  /// With the safety filter: the steps where it changed the twist, and
  /// where it found no safe twist (zero commanded).
  std::optional<long long> safety_changed_steps, safety_infeasible_steps;
  /// Per moving body, its name and smallest clearances (not in scenes.csv:
  /// the study's body_clearance.csv).
  std::vector<std::string> body_names;
  std::vector<BodyClearance> body_clearance;
  /// The controller's compute (wall clock, s; not in scenes.csv: it is the
  /// machine's, not the run's): all of it, and its per-cloud decisions.
  double controller_time_s{0.0};
  double frame_time_s{0.0};
  double frame_time_max_s{0.0};
  /// The safety filter's compute (wall clock, s; not in scenes.csv).
  double safety_map_time_s{0.0}, safety_filter_time_s{0.0};
};

/// Fills the loop's figures of a scene: steps, settled, duration, the final
/// pose and the accumulated metrics (the visibility is the protocol's);
/// `body_names` name the bodies of the collision accounting, if any.
void FillFromLoop(const ServoLoopResult& loop, SceneResult* result,
                  const std::vector<std::string>& body_names = {});

/// scenes.csv's columns: seed, initial_visible, final_visible, duration_s
/// (s), settled, success, min_r_hat (m), final_distance_roi (m), final_theta
/// (rad), max_linear_speed (m/s), max_angular_speed (rad/s),
/// saturated_steps, steps, path_length (m), max_roll_change (rad),
/// nearest_obstacle (m), time_to_unveil (s; empty if never), frames, and the
/// collision accounting's CollisionSummaryFields(), joint_limit_steps,
/// safety_changed_steps and safety_infeasible_steps (each empty where the
/// run has none).
const FieldTable<SceneResult>& SceneResultFields();

/// A row of body_clearance.csv: one body's smallest clearances in one scene.
struct BodyClearanceRow {
  std::uint64_t seed{0};
  std::string body;
  BodyClearance clearance;
};
/// body_clearance.csv's columns: seed, body, clearance_leaf, _rigid,
/// _fruit, _ooi, _env, _self (m).
const FieldTable<BodyClearanceRow>& BodyClearanceFields();
/// The rows of the results' bodies, scene by scene.
std::vector<BodyClearanceRow> BodyClearanceRows(const std::vector<SceneResult>& results);

struct StudySummary {
  int scenes{0};
  double success_rate{0.0};
  double initial_visible_mean{0.0};
  double final_visible_mean{0.0};
  /// Over all scenes, an unsettled one counting as t_max (a lower bound).
  double duration_mean_s{0.0};
  double duration_median_s{0.0};
  double duration_max_s{0.0};
  double duration_mean_settled_s{0.0};  ///< over settled scenes only
  int unsettled{0};
  double min_r_hat{0.0};        ///< smallest r̂ over every scene
  int scenes_r_hat_nonpositive{0};  ///< scenes where a ray entered a d_c sphere
  int scenes_saturated{0};          ///< scenes where a velocity limit acted at least once
  double path_length_mean{0.0};     ///< m
  double max_roll_change{0.0};      ///< largest over every scene (rad)
  double nearest_obstacle{0.0};     ///< nearest over every scene (m), +∞ if none
  double saturated_step_fraction{0.0};  ///< of all control steps, those saturated
  int scenes_unveiled{0};               ///< scenes unveiled at some time (success: at the end)
  /// Over scenes_unveiled (s); missing when none.
  std::optional<double> time_to_unveil_mean_s;
  /// The collision accounting over the scenes that have it (missing when
  /// none has): the scenes with a collision (contact with anything but a
  /// leaf, or the arm with itself), with a leaf contact, with a
  /// self-collision, with a joint at its limit; the shares of the first
  /// two; the deepest penetration (m) and the smallest clearances (m).
  std::optional<int> collision_runs, leaf_contact_runs, self_collision_runs, joint_limit_runs;
  std::optional<double> collision_run_share, leaf_contact_run_share, max_penetration;
  std::optional<double> clearance_rigid, clearance_ooi, clearance_leaf;
  // The machine's figures (wall clock; not compared between runs):
  double wall_time_s{0.0};
  double controller_time_s{0.0};      ///< in the controller, every scene (s)
  double frame_time_s{0.0};           ///< of it, in its per-cloud decisions (s)
  double compute_step_mean_ms{0.0};   ///< controller_time_s per control step (ms)
  double compute_frame_mean_ms{0.0};  ///< frame_time_s per cloud (ms)
  double compute_frame_max_ms{0.0};   ///< the longest per-cloud decision (ms)
  /// The safety filter's: per control step, and its map's update per cloud
  /// (ms); missing without the filter.
  std::optional<double> compute_safety_step_mean_ms, compute_map_update_mean_ms;
  std::optional<double> safety_map_time_s, safety_filter_time_s;  ///< their totals (s)
  /// The share of control steps the filter changed (missing without it).
  std::optional<double> safety_changed_step_fraction;
};

/// The machine's figures of a study: its wall time and the controller's.
struct StudyTiming {
  double wall_time_s{0.0};
  double controller_time_s{0.0};
  double frame_time_s{0.0};
  double frame_time_max_s{0.0};
  double safety_map_time_s{0.0}, safety_filter_time_s{0.0};
};
/// The scenes' controller times added up (the longest decision: their largest).
StudyTiming TimingOf(const std::vector<SceneResult>& results, double wall_time_s);

StudySummary Summarize(const std::vector<SceneResult>& results, const StudyTiming& timing);
inline StudySummary Summarize(const std::vector<SceneResult>& results, double wall_time_s) {
  return Summarize(results, TimingOf(results, wall_time_s));
}

/// summary.json's members, in order.
const FieldTable<StudySummary>& StudySummaryFields();

/// A scene's trajectory file (unveil-study --trajectories):
/// DIR/scene_<seed>.csv, one row per step through `fields`.
class TrajectoryWriter {
 public:
  TrajectoryWriter(const std::string& dir, std::uint64_t seed, FieldTable<StepRecord> fields);
  void Write(const StepRecord& step) { writer_.Write(step); }

 private:
  std::string path_;
  std::ofstream out_;
  CsvTableWriter<StepRecord> writer_;
};

}  // namespace unveil
