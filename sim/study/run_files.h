#pragma once
/// @file
/// An experiment's output folder, whichever loop ran it (in one process or
/// over LCM): run.csv (one StepRecord per control step, RunCsvColumns()),
/// run.json (the setup, every parameter as run, the summary and the units of
/// both files) and initial.png / final.png (the camera images, 4x enlarged,
/// the segmented OOI outlined in yellow). Through the one field-table writer.

#include <fstream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "lib/loop/step_record.h"
#include "sim/camera_sensor.h"
#include "sim/study/closed_loop.h"

namespace unveil {

/// run.json's "summary".
struct RunSummary {
  int ooi_points_start{0}, ooi_points_end{0};
  int ooi_pixels_start{0}, ooi_pixels_end{0};
  double final_distance_roi{0.0};  ///< m
  double final_theta{0.0};         ///< rad
  double duration_s{0.0};          ///< when the final quiet stretch began; t_max when unsettled
  bool settled{false};
  long long frames{0}, steps{0};
  double wall_time_s{0.0};
  /// A run paced in real time (unveil-sim): the steps that started over a
  /// period behind the wall clock, and the most any step was behind (s).
  /// Missing for a run that is not paced (the in-process experiment).
  std::optional<long long> late_steps;
  std::optional<double> max_lag_s;
  /// The collision accounting and the steps at a joint limit, where the run
  /// has them (scene_result.h's SceneResult has the same).
  std::optional<CollisionSummary> collisions;
  std::optional<long long> joint_limit_steps;
};
const FieldTable<RunSummary>& RunSummaryFields();
/// The summary of a run from its first and last frames and the loop's
/// figures (the final pose is that of the last row: the loop stops before
/// moving again).
RunSummary SummarizeRun(const ObservedFrame& first, const ObservedFrame& last, const FinalPose& final_pose,
                        bool settled, double duration, long long frames, long long steps, double wall_time_s);
RunSummary SummarizeRun(const ClosedLoopResult& result);

/// The scene, the camera mount, the camera and the segmentation of a run.
nlohmann::ordered_json ExperimentSetupJson(const SceneDescription& scene, const SegmentationParams& segmentation);
/// The in-process experiment's parameters: rates, time limit, settling and the task's.
nlohmann::ordered_json ClosedLoopParametersJson(const ClosedLoopConfig& config);

class RunRecordWriter {
 public:
  /// run.csv in `dir`, with the own diagnostics of `controller` (none for
  /// "": over LCM the servo's status does not carry them).
  explicit RunRecordWriter(const std::string& dir, const std::string& controller = "");
  void Row(const StepRecord& step) { csv_->Write(step); }
  /// run.json: `setup` with "parameters" and "summary" added; the images.
  void Finish(nlohmann::ordered_json setup, const nlohmann::ordered_json& parameters, const RunSummary& summary,
              const ObservedFrame& first, const ObservedFrame& last);
  /// The same for an in-process experiment.
  void Finish(const ClosedLoopConfig& config, const ClosedLoopResult& result);

 private:
  std::string dir_;
  std::ofstream file_;
  std::unique_ptr<CsvTableWriter<StepRecord>> csv_;
};

}  // namespace unveil
