#include "sim/study_files.h"

#include "lib/common/check.h"
#include "lib/controller/task_params_file.h"

namespace unveil {

void WriteScenesCsv(const std::string& path, const std::vector<SceneResult>& results) {
  std::ofstream out = OpenOutputFile(path);
  CsvTableWriter<SceneResult> writer(&out, SceneResultFields(), path);
  for (const SceneResult& r : results) writer.Write(r);
}

void WriteSummaryJson(const std::string& path, const StudySummary& summary,
                      const nlohmann::ordered_json& parameters) {
  nlohmann::ordered_json json = ToJsonObject(summary, StudySummaryFields());
  json["parameters"] = parameters;
  json["units"] = {{"summary", DescribeFields(StudySummaryFields())},
                   {"scenes_csv", DescribeFields(SceneResultFields())}};
  WriteJsonFile(path, json);
}

nlohmann::ordered_json StudyParametersJson(const StudyConfig& config) {
  nlohmann::ordered_json p = nlohmann::ordered_json::object();
  p["protocol"] = config.protocol;
  p["params_file"] = config.params_file;
  p["seed"] = config.seed;
  p["points"] = config.points;
  p["obstacles"] = 5;
  p["obstacle_radius"] = JsonNumber(config.obstacle_radius);
  p["fov"] = config.fov.ToString();
  p["obstacle_points"] = ToString(config.obstacle_model);
  p["surface_spacing"] = JsonNumber(config.surface_spacing);
  p["dt"] = JsonNumber(config.dt);
  p["t_max"] = JsonNumber(config.t_max);
  p["settle_threshold"] = JsonNumber(config.settle_threshold);
  p["settle_hold"] = JsonNumber(config.settle_hold);
  p["threads"] = ResolvedThreads(config);
  p.update(TaskParamsJson(config.task));
  return p;
}

}  // namespace unveil
