#include "sim/study/run_files.h"

#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lib/common/check.h"
#include "lib/controller/task_params_file.h"
#include "sim/study/scene_result.h"

namespace unveil {
namespace {

// The camera image, 4x larger, with the segmented OOI outlined in yellow.
void WriteOverlay(const std::string& path, const ObservedFrame& o) {
  cv::Mat big, mask;
  cv::resize(o.frame.bgr, big, cv::Size(), 4, 4, cv::INTER_NEAREST);
  cv::resize(o.segmentation, mask, cv::Size(), 4, 4, cv::INTER_NEAREST);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(big, contours, -1, cv::Scalar(0, 255, 255), 2);
  const std::string label = "t = " + std::to_string(o.t).substr(0, 5) + " s, OOI points " +
                            std::to_string(o.n_ooi);
  cv::putText(big, label, cv::Point(12, 32), cv::FONT_HERSHEY_SIMPLEX, 0.9, cv::Scalar(0, 0, 0), 4);
  cv::putText(big, label, cv::Point(12, 32), cv::FONT_HERSHEY_SIMPLEX, 0.9, cv::Scalar(255, 255, 255), 2);
  UNVEIL_THROW_UNLESS(cv::imwrite(path, big), path << ": cannot write");
}

}  // namespace

const FieldTable<RunSummary>& RunSummaryFields() {
  using S = RunSummary;
  static const FieldTable<RunSummary> table = {
      {"ooi_points_start", "", 0, [](const S& s) -> FieldValue { return static_cast<long long>(s.ooi_points_start); }},
      {"ooi_points_end", "", 0, [](const S& s) -> FieldValue { return static_cast<long long>(s.ooi_points_end); }},
      {"ooi_pixels_start", "", 0, [](const S& s) -> FieldValue { return static_cast<long long>(s.ooi_pixels_start); }},
      {"ooi_pixels_end", "", 0, [](const S& s) -> FieldValue { return static_cast<long long>(s.ooi_pixels_end); }},
      {"final_distance_roi", "m", 0, [](const S& s) -> FieldValue { return s.final_distance_roi; }},
      {"final_theta", "rad", 0, [](const S& s) -> FieldValue { return s.final_theta; }},
      {"duration_s", "s", 0, [](const S& s) -> FieldValue { return s.duration_s; }},
      {"settled", "", 0, [](const S& s) -> FieldValue { return s.settled; }},
      {"frames", "", 0, [](const S& s) -> FieldValue { return s.frames; }},
      {"steps", "", 0, [](const S& s) -> FieldValue { return s.steps; }},
      {"wall_time_s", "s", 0, [](const S& s) -> FieldValue { return s.wall_time_s; }},
      {"late_steps", "", 0,
       [](const S& s) -> FieldValue { return s.late_steps ? FieldValue(*s.late_steps) : FieldValue(kMissing); }},
      MemberField<S>("max_lag_s", "s", &S::max_lag_s),
  };
  static const FieldTable<RunSummary> with_collisions = [] {
    FieldTable<RunSummary> t = table;
    for (Field<S>& f : OptionalPartFields(CollisionSummaryFields(), &S::collisions)) t.push_back(std::move(f));
    t.push_back(MemberField("joint_limit_steps", "", &S::joint_limit_steps));
    return t;
  }();
  return with_collisions;
}

RunSummary SummarizeRun(const ObservedFrame& first, const ObservedFrame& last, const FinalPose& final_pose,
                        bool settled, double duration, long long frames, long long steps, double wall_time_s) {
  RunSummary s;
  s.ooi_points_start = first.n_ooi;
  s.ooi_points_end = last.n_ooi;
  s.ooi_pixels_start = first.visible_ooi_px;
  s.ooi_pixels_end = last.visible_ooi_px;
  s.final_distance_roi = final_pose.dist_roi;
  s.final_theta = final_pose.theta;
  s.duration_s = duration;
  s.settled = settled;
  s.frames = frames;
  s.steps = steps;
  s.wall_time_s = wall_time_s;
  return s;
}

RunSummary SummarizeRun(const ClosedLoopResult& r) {
  const ServoLoopResult& loop = r.loop;
  RunSummary s = SummarizeRun(r.first, r.last, loop.final_pose, loop.settled, loop.duration, loop.frames,
                              loop.steps, loop.wall_time_s);
  if (loop.metrics.collisions) s.collisions = loop.metrics.collisions->Summary();
  s.joint_limit_steps = loop.metrics.joint_limit_steps;
  return s;
}

nlohmann::ordered_json ExperimentSetupJson(const SceneDescription& scene, const SegmentationParams& g) {
  const Eigen::Isometry3d& X = scene.X_EC;
  const Eigen::Quaterniond q(X.linear());
  const RaycastCameraParams& c = scene.camera;
  nlohmann::ordered_json json;
  json["scene"] = scene.path;
  json["camera_mount"] = {
      {"position", {JsonNumber(X.translation().x()), JsonNumber(X.translation().y()), JsonNumber(X.translation().z())}},
      {"quaternion_wxyz", {JsonNumber(q.w()), JsonNumber(q.x()), JsonNumber(q.y()), JsonNumber(q.z())}}};
  json["camera"] = {{"width", c.width},
                    {"height", c.height},
                    {"fx", JsonNumber(c.intrinsics.fx)},
                    {"fy", JsonNumber(c.intrinsics.fy)},
                    {"cx", JsonNumber(c.intrinsics.cx)},
                    {"cy", JsonNumber(c.intrinsics.cy)},
                    {"stride", c.stride},
                    {"engine", RayEngineName(c.engine)},
                    {"min_depth", JsonNumber(c.min_depth)},
                    {"max_depth", JsonNumber(c.max_depth)},
                    {"depth_noise", JsonNumber(c.depth_noise)},
                    {"color_noise", JsonNumber(c.color_noise)},
                    {"seed", c.seed}};
  nlohmann::ordered_json& seg = json["segmentation"];
  seg["model"] = g.model;
  if (g.model == "gmm") {
    seg["gmm"] = {{"log_ratio_min", JsonNumber(g.gmm.log_ratio_min)},
                  {"object_components", g.gmm.object.size()},
                  {"other_components", g.gmm.other.size()}};
  } else {
    seg.update({{"hue_low_max", g.hue_low_max},       {"hue_high_min", g.hue_high_min},
                {"saturation_min", g.saturation_min}, {"saturation_max", g.saturation_max},
                {"value_min", g.value_min},           {"value_max", g.value_max}});
  }
  seg.update({{"open_kernel", g.open_kernel}, {"close_kernel", g.close_kernel}, {"min_blob_area", g.min_blob_area}});
  return json;
}

namespace {

// The in-process experiment's own parameters (the task's are its file's fields).
FieldTable<ClosedLoopConfig> ClosedLoopParameterFields() {
  using C = ClosedLoopConfig;
  FieldTable<C> t;
  t.push_back(MemberField("camera_rate", "Hz", &C::camera_rate));
  t.push_back(MemberField("control_rate", "Hz", &C::control_rate));
  t.push_back(MemberField("t_max", "s", &C::t_max));
  t.push_back(MemberField("settle_threshold", "", &C::settle_threshold));
  t.push_back(MemberField("settle_hold", "s", &C::settle_hold));
  t.push_back(MemberField("latency_min", "s", &C::latency_min));
  t.push_back(MemberField("latency_max", "s", &C::latency_max));
  t.push_back({"depth_cleaning.depth_edge_ratio", "", 0,
               [](const C& c) -> FieldValue { return c.depth_cleaning.edge_ratio; }});
  t.push_back({"depth_cleaning.speckle_max_area", "px", 0,
               [](const C& c) -> FieldValue { return static_cast<long long>(c.depth_cleaning.speckle_max_area); }});
  t.push_back({"depth_cleaning.speckle_max_step", "m", 0,
               [](const C& c) -> FieldValue { return c.depth_cleaning.speckle_max_step; }});
  const auto fault = [&t](const char* name, const char* unit, auto member) {
    t.push_back({std::string("perception_faults.") + name, unit, 0, [member](const C& c) -> FieldValue {
                   using T = std::remove_cv_t<std::remove_reference_t<decltype(c.faults.*member)>>;
                   if constexpr (std::is_same_v<T, double>) {
                     return c.faults.*member;
                   } else {
                     return static_cast<long long>(c.faults.*member);
                   }
                 }});
  };
  fault("flying_fraction", "", &PerceptionFaults::flying_fraction);
  fault("shadow_baseline", "m", &PerceptionFaults::shadow_baseline);
  fault("hole_blobs", "", &PerceptionFaults::hole_blobs);
  fault("hole_blob_size", "px", &PerceptionFaults::hole_blob_size);
  fault("edge_jump", "m", &PerceptionFaults::edge_jump);
  fault("miss_fraction", "", &PerceptionFaults::miss_fraction);
  fault("false_blobs", "", &PerceptionFaults::false_blobs);
  fault("false_blob_size", "px", &PerceptionFaults::false_blob_size);
  fault("seed", "", &PerceptionFaults::seed);
  return t;
}

}  // namespace

nlohmann::ordered_json ClosedLoopParametersJson(const ClosedLoopConfig& config) {
  nlohmann::ordered_json p = ToNestedJsonObject(config, ClosedLoopParameterFields());
  p["safety"] = SafetyParamsJson(config.safety);
  p.update(TaskParamsJson(config.TaskParams()));
  return p;
}

RunRecordWriter::RunRecordWriter(const std::string& dir, const std::string& controller) : dir_(dir) {
  std::filesystem::create_directories(dir);
  file_ = OpenOutputFile(dir + "/run.csv");
  csv_ = std::make_unique<CsvTableWriter<StepRecord>>(&file_, StepFieldsWithOwn(RunCsvColumns(), controller),
                                                      dir + "/run.csv");
}

void RunRecordWriter::Finish(nlohmann::ordered_json setup, const nlohmann::ordered_json& parameters,
                             const RunSummary& summary, const ObservedFrame& first, const ObservedFrame& last) {
  WriteOverlay(dir_ + "/initial.png", first);
  WriteOverlay(dir_ + "/final.png", last);
  setup["parameters"] = parameters;
  setup["summary"] = ToJsonObject(summary, RunSummaryFields());
  setup["units"] = {{"summary", DescribeFields(RunSummaryFields())}, {"run_csv", DescribeFields(csv_->fields())}};
  WriteJsonFile(dir_ + "/run.json", setup);
}

void RunRecordWriter::Finish(const ClosedLoopConfig& config, const ClosedLoopResult& r) {
  nlohmann::ordered_json setup = ExperimentSetupJson(config.scene, config.segmentation);
  if (const auto& c = r.loop.metrics.collisions) {
    // Each body's smallest clearances (body_clearance.csv's columns but the seed).
    const FieldTable<BodyClearanceRow> fields = [] {
      FieldTable<BodyClearanceRow> t = BodyClearanceFields();
      t.erase(t.begin());
      return t;
    }();
    nlohmann::ordered_json bodies = nlohmann::ordered_json::array();
    for (std::size_t b = 0; b < c->min_clearance.size() && b < r.body_names.size(); ++b) {
      bodies.push_back(ToJsonObject(BodyClearanceRow{0, r.body_names[b], c->min_clearance[b]}, fields));
    }
    setup["body_clearance"] = bodies;
  }
  // The arm's collision bodies at the start joints, and its joint origins
  // (plot_run.py's robot.png draws them).
  const Ur5eModel model = RobotOf(config.scene);
  const auto vec = [](const Eigen::Vector3d& v) { return nlohmann::ordered_json::array({v.x(), v.y(), v.z()}); };
  nlohmann::ordered_json placed_json = nlohmann::ordered_json::array();
  const std::vector<RobotBody> bodies = Ur5eBodies(model, config.scene.bodies);
  const std::vector<PlacedBody> placed = PlaceBodies(model, bodies, config.scene.start_joints);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    nlohmann::ordered_json body = {{"name", bodies[b].name}};
    if (placed[b].shape == BodyShape::kCapsule) {
      body["shape"] = "capsule";
      body["a"] = vec(placed[b].capsule.a_W);
      body["b"] = vec(placed[b].capsule.b_W);
      body["radius"] = placed[b].capsule.radius;
    } else {
      body["shape"] = "box";
      body["center"] = vec(placed[b].box.X_WB.translation());
      for (int k = 0; k < 3; ++k) body["axes"].push_back(vec(placed[b].box.X_WB.linear().col(k)));
      body["half_extents"] = vec(placed[b].box.half_extents);
    }
    placed_json.push_back(body);
  }
  nlohmann::ordered_json joints_json = nlohmann::ordered_json::array();
  for (const Eigen::Isometry3d& X : LinkFrames(model, config.scene.start_joints)) joints_json.push_back(vec(X.translation()));
  setup["robot_bodies"] = placed_json;
  setup["link_origins"] = joints_json;
  Finish(std::move(setup), ClosedLoopParametersJson(config), SummarizeRun(r), r.first, r.last);
}

}  // namespace unveil
