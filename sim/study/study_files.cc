#include "sim/study/study_files.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "lib/common/check.h"
#include "lib/controller/task_params_file.h"
#include "sim/sphere_scenes.h"
#include "sim/study/run_files.h"

namespace unveil {

void WriteScenesCsv(const std::string& path, const std::vector<SceneResult>& results) {
  std::ofstream out = OpenOutputFile(path);
  CsvTableWriter<SceneResult> writer(&out, SceneResultFields(), path);
  for (const SceneResult& r : results) writer.Write(r);
}

void WriteBodyClearanceCsv(const std::string& path, const std::vector<SceneResult>& results) {
  const std::vector<BodyClearanceRow> rows = BodyClearanceRows(results);
  if (rows.empty()) return;
  std::ofstream out = OpenOutputFile(path);
  CsvTableWriter<BodyClearanceRow> writer(&out, BodyClearanceFields(), path);
  for (const BodyClearanceRow& row : rows) writer.Write(row);
}

void ReadBodyClearanceCsv(const std::string& path, std::vector<SceneResult>* results) {
  if (!std::filesystem::exists(path)) return;
  for (const BodyClearanceRow& row : ReadCsvTable(path, BodyClearanceFields())) {
    const auto it = std::find_if(results->begin(), results->end(),
                                 [&](const SceneResult& r) { return r.seed == row.seed; });
    UNVEIL_THROW_UNLESS(it != results->end(), path << ": seed " << row.seed << " is not a scene of scenes.csv");
    it->body_names.push_back(row.body);
    it->body_clearance.push_back(row.clearance);
  }
}

std::vector<SceneResult> ReadScenesCsv(const std::string& path) { return ReadCsvTable(path, SceneResultFields()); }

void WriteSummaryJson(const std::string& path, const StudySummary& summary,
                      const nlohmann::ordered_json& parameters) {
  nlohmann::ordered_json json = ToJsonObject(summary, StudySummaryFields());
  json["parameters"] = parameters;
  json["units"] = {{"summary", DescribeFields(StudySummaryFields())},
                   {"scenes_csv", DescribeFields(SceneResultFields())}};
  WriteJsonFile(path, json);
}

nlohmann::ordered_json StudyParametersJson(const StudyConfig& config) {
  using C = StudyConfig;
  FieldTable<C> t;
  t.push_back({"protocol", "", 0, [](const C& c) -> FieldValue { return c.protocol; }});
  t.push_back({"params_file", "", 0, [](const C& c) -> FieldValue { return c.params_file; }});
  t.push_back(MemberField("seed", "", &C::seed));
  t.push_back(MemberField("points", "", &C::points));
  t.push_back({"obstacles", "", 0, [](const C&) -> FieldValue { return static_cast<long long>(kSphereSceneObstacles); }});
  t.push_back(MemberField("obstacle_radius", "m", &C::obstacle_radius));
  t.push_back({"fov", "", 0, [](const C& c) -> FieldValue { return c.fov.ToString(); }});
  t.push_back({"obstacle_points", "", 0, [](const C& c) -> FieldValue { return ToString(c.obstacle_model); }});
  t.push_back(MemberField("surface_spacing", "m", &C::surface_spacing));
  t.push_back(MemberField("dt", "s", &C::dt));
  t.push_back(MemberField("t_max", "s", &C::t_max));
  t.push_back(MemberField("settle_threshold", "", &C::settle_threshold));
  t.push_back(MemberField("settle_hold", "s", &C::settle_hold));
  t.push_back({"threads", "", 0, [](const C& c) -> FieldValue { return static_cast<long long>(ResolvedThreads(c)); }});
  nlohmann::ordered_json p = ToNestedJsonObject(config, t);
  p.update(TaskParamsJson(config.task));
  return p;
}

nlohmann::ordered_json VineStudyParametersJson(const VineStudyConfig& config) {
  using C = VineStudyConfig;
  FieldTable<C> t;
  t.push_back({"protocol", "", 0, [](const C& c) -> FieldValue { return c.protocol; }});
  t.push_back({"perception", "", 0, [](const C&) -> FieldValue { return std::string("camera"); }});
  t.push_back({"scene", "", 0, [](const C& c) -> FieldValue { return c.scene_path; }});
  t.push_back(MemberField("seed", "", &C::seed));
  if (config.plant()) {
    t.push_back({"plant.leaf_grid", "", 0,
                 [](const C& c) -> FieldValue { return static_cast<long long>(c.plant_leaf_grid); }});
  }
  if (config.draws_start()) {
    t.push_back({"start.distance_min", "m", 0, [](const C& c) -> FieldValue { return c.start.distance_min; }});
    t.push_back({"start.distance_max", "m", 0, [](const C& c) -> FieldValue { return c.start.distance_max; }});
    t.push_back({"start.angle_max", "deg", 0, [](const C& c) -> FieldValue { return c.start.angle_max_deg; }});
    t.push_back({"start.direction", "", 0, [](const C& c) -> FieldValue {
                   if (!c.start.direction) return std::string("toward the scene's start camera");
                   const Eigen::Vector3d& d = *c.start.direction;
                   return FormatNumber(d.x(), 0) + "," + FormatNumber(d.y(), 0) + "," + FormatNumber(d.z(), 0);
                 }});
    t.push_back({"start.visible_max", "", 0, [](const C& c) -> FieldValue { return c.start.visible_max; }});
  } else {
    t.push_back(MemberField("leaf_jitter", "m", &C::leaf_jitter));
    t.push_back(MemberField("leaf_yaw_jitter_deg", "deg", &C::leaf_yaw_jitter));
  }
  t.push_back(MemberField("success_ratio", "", &C::success_ratio));
  nlohmann::ordered_json p = ToNestedJsonObject(config, t);
  p.update(ClosedLoopParametersJson(config.loop));
  return p;
}

StudyShard ParseShard(const std::string& text) {
  StudyShard shard;
  const std::size_t slash = text.find('/');
  bool ok = slash != std::string::npos;
  long long k = 0, n = 0;
  ok = ok && ParseCell(text.substr(0, slash), &k) && ParseCell(text.substr(slash + 1), &n);
  UNVEIL_THROW_UNLESS(ok && n >= 1 && n <= 100000 && k >= 1 && k <= n,
                      "--shard must be K/N with 1 <= K <= N, got '" << text << "'");
  shard.index = static_cast<int>(k);
  shard.count = static_cast<int>(n);
  return shard;
}

std::pair<int, int> ShardScenes(int scenes, const StudyShard& shard) {
  const long long begin = static_cast<long long>(scenes) * (shard.index - 1) / shard.count;
  const long long end = static_cast<long long>(scenes) * shard.index / shard.count;
  return {static_cast<int>(begin), static_cast<int>(end - begin)};
}

void MarkShard(const StudyShard& shard, int scenes, nlohmann::ordered_json* parameters) {
  (*parameters)["shard"] = {{"index", shard.index}, {"count", shard.count}, {"scenes", scenes}};
}

MergedStudy MergeStudyParts(const std::vector<std::string>& dirs) {
  UNVEIL_THROW_UNLESS(!dirs.empty(), "--merge needs the folders of the parts");
  MergedStudy merged;
  std::vector<bool> have;
  int scenes = 0;
  for (const std::string& dir : dirs) {
    const std::string summary_path = dir + "/summary.json";
    std::ifstream in(summary_path);
    UNVEIL_THROW_UNLESS(in.good(), summary_path << ": cannot open");
    nlohmann::ordered_json summary;
    try {
      summary = nlohmann::ordered_json::parse(in);
    } catch (const std::exception& e) {
      UNVEIL_THROW_UNLESS(false, summary_path << ": not JSON: " << e.what());
    }
    UNVEIL_THROW_UNLESS(summary.contains("parameters") && summary["parameters"].contains("shard"),
                        summary_path << ": not a shard's summary (no parameters.shard; made by --shard K/N)");
    nlohmann::ordered_json parameters = summary["parameters"];
    const nlohmann::ordered_json shard = parameters["shard"];
    parameters.erase("shard");
    const int index = shard.value("index", 0), count = shard.value("count", 0);
    if (merged.parameters.is_null()) {
      merged.parameters = parameters;
      scenes = shard.value("scenes", 0);
      have.assign(static_cast<std::size_t>(std::max(count, 0)), false);
    }
    nlohmann::ordered_json a = merged.parameters, b = parameters;
    a.erase("threads");
    b.erase("threads");
    UNVEIL_THROW_UNLESS(a == b, summary_path << ": its parameters differ from " << dirs.front()
                                             << "'s: not a part of the same study");
    UNVEIL_THROW_UNLESS(count == static_cast<int>(have.size()) && index >= 1 && index <= count &&
                            shard.value("scenes", 0) == scenes,
                        summary_path << ": shard " << index << "/" << count << " of " << shard.value("scenes", 0)
                                     << " scenes does not belong with " << dirs.front() << "'s");
    UNVEIL_THROW_UNLESS(!have[static_cast<std::size_t>(index - 1)],
                        summary_path << ": shard " << index << "/" << count << " given twice");
    have[static_cast<std::size_t>(index - 1)] = true;
    auto number = [&summary](const char* name) {  // (written exactly, by the field table)
      const auto it = summary.find(name);
      return it != summary.end() && it->is_number() ? it->get<double>() : 0.0;
    };
    merged.timing.wall_time_s += number("wall_time_s");
    merged.timing.controller_time_s += number("controller_time_s");
    merged.timing.frame_time_s += number("frame_time_s");
    merged.timing.frame_time_max_s = std::max(merged.timing.frame_time_max_s, 1e-3 * number("compute_frame_max_ms"));
    merged.timing.safety_map_time_s += number("safety_map_time_s");
    merged.timing.safety_filter_time_s += number("safety_filter_time_s");
    std::vector<SceneResult> part = ReadScenesCsv(dir + "/scenes.csv");
    ReadBodyClearanceCsv(dir + "/body_clearance.csv", &part);
    for (SceneResult& r : part) merged.results.push_back(std::move(r));
  }
  for (std::size_t k = 0; k < have.size(); ++k) {
    UNVEIL_THROW_UNLESS(have[k], "--merge: shard " << k + 1 << "/" << have.size() << " is missing");
  }
  std::sort(merged.results.begin(), merged.results.end(),
            [](const SceneResult& x, const SceneResult& y) { return x.seed < y.seed; });
  const std::uint64_t seed = merged.parameters.value("seed", std::uint64_t{0});
  UNVEIL_THROW_UNLESS(static_cast<int>(merged.results.size()) == scenes,
                      "--merge: the parts hold " << merged.results.size() << " scenes, the study " << scenes);
  for (std::size_t k = 0; k < merged.results.size(); ++k) {
    UNVEIL_THROW_UNLESS(merged.results[k].seed == seed + k,
                        "--merge: seed " << seed + k << " is missing or repeated in the parts");
  }
  return merged;
}

const FieldTable<ComparisonRow>& ComparisonFields() {
  using C = ComparisonRow;
  // The summary's own fields, each read through the row.
  auto from_summary = [](const std::string& name) {
    for (const Field<StudySummary>& f : StudySummaryFields()) {
      if (f.name != name) continue;
      Field<C> field;
      field.name = f.name;
      field.unit = f.unit;
      field.precision = 4;  // a table to read: the exact figures are in each study's summary.json
      field.get = [get = f.get](const C& c) { return get(c.summary); };
      return field;
    }
    throw std::logic_error("ComparisonFields: no summary field '" + name + "'");
  };
  static const FieldTable<ComparisonRow> table = [&] {
    FieldTable<ComparisonRow> t = {
        {"protocol", "", 0, [](const C& c) -> FieldValue { return c.protocol; }},
        {"controller", "", 0, [](const C& c) -> FieldValue { return c.controller; }},
    };
    for (const char* name : {"scenes", "success_rate", "final_visible_mean", "scenes_unveiled", "time_to_unveil_mean_s",
                             "duration_mean_s", "unsettled", "path_length_mean", "max_roll_change",
                             "nearest_obstacle", "collision_runs", "collision_run_share", "leaf_contact_runs",
                             "leaf_contact_run_share", "self_collision_runs", "max_penetration",
                             "clearance_rigid", "clearance_ooi", "compute_step_mean_ms", "compute_frame_mean_ms",
                             "compute_frame_max_ms", "wall_time_s"}) {
      t.push_back(from_summary(name));
    }
    return t;
  }();
  return table;
}

void WriteComparison(const std::string& dir, const std::vector<ComparisonRow>& rows) {
  const std::string csv_path = dir + "/comparison.csv";
  std::ofstream out = OpenOutputFile(csv_path);
  CsvTableWriter<ComparisonRow> writer(&out, ComparisonFields(), csv_path);
  for (const ComparisonRow& row : rows) writer.Write(row);
  WriteMarkdownTable(dir + "/comparison.md", rows, ComparisonFields());
}

}  // namespace unveil
