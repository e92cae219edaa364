#include "sim/closed_loop.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lib/common/check.h"
#include "lib/perception/rgbd_to_cloud.h"
#include "sim/study.h"

namespace unveil {

void ClosedLoopConfig::Validate() const {
  UNVEIL_THROW_UNLESS(std::isfinite(camera_rate) && camera_rate > 0.0 && camera_rate <= control_rate,
                      "--camera-rate must be in (0, control rate], got " << camera_rate);
  UNVEIL_THROW_UNLESS(std::isfinite(control_rate) && control_rate > 0.0 && control_rate <= 10000.0,
                      "--control-rate must be in (0, 10000] Hz, got " << control_rate);
  UNVEIL_THROW_UNLESS(std::isfinite(t_max) && t_max > 0.0 && t_max <= 3600.0,
                      "--t-max must be in (0, 3600] s, got " << t_max);
  UNVEIL_THROW_UNLESS(settle_threshold > 0.0, "--settle-threshold must be > 0, got " << settle_threshold);
  UNVEIL_THROW_UNLESS(settle_hold >= 0.0, "--settle-hold must be >= 0, got " << settle_hold);
  task.Validate();
  segmentation.Validate();
}

bool IsFrameStep(long long step, double camera_rate, double control_rate) {
  auto frame_of = [&](long long s) {
    return static_cast<long long>(std::floor(s * camera_rate / control_rate + 1e-9));
  };
  return step == 0 || frame_of(step) != frame_of(step - 1);
}

ObservedFrame ObserveScene(RaycastCamera* camera, const Eigen::Isometry3d& X_WC,
                           const RedSegmentationParams& segmentation, double t, Points3* ooi,
                           Points3* obstacles) {
  ObservedFrame o;
  o.t = t;
  o.X_WC = X_WC;
  o.frame = camera->Render(X_WC);
  o.segmentation = SegmentRed(o.frame.bgr, segmentation);
  CloudOptions options;  // the camera already rendered at its stride
  options.min_depth = camera->params().min_depth;
  options.max_depth = camera->params().max_depth;
  const auto cloud = RgbdToCloud(o.frame.bgr, o.frame.depth, o.segmentation, o.frame.intrinsics, options);
  ClassifiedPoints points = SplitByLabel(*cloud);
  o.n_ooi = static_cast<int>(points.ooi_C.cols());
  o.n_obstacle = static_cast<int>(points.obstacle_C.cols());
  *ooi = std::move(points.ooi_C);
  *obstacles = std::move(points.obstacle_C);
  return o;
}

ClosedLoopResult RunClosedLoop(const ClosedLoopConfig& config,
                               const std::function<void(const ClosedLoopStep&)>& on_step) {
  config.Validate();
  const auto start = std::chrono::steady_clock::now();
  const SceneDescription& scene = config.scene;
  const Ur5eModel robot = RobotOf(scene);
  RaycastCamera camera(scene.primitives, scene.camera);
  UnveilTaskParams params = config.task;
  params.reaching.roi_radius = scene.roi_radius;
  params.control_period = 1.0 / config.control_rate;
  UnveilTask task(params);

  const double dt = params.control_period;
  const int max_steps = static_cast<int>(std::floor(config.t_max / dt + 1e-9));
  SettleDetector settle(config.settle_threshold, static_cast<int>(std::llround(config.settle_hold / dt)));

  ClosedLoopResult result;
  Joints q = scene.start_joints;
  Points3 ooi, obstacles;
  int step = 0;
  for (;; ++step) {
    const double t = step * dt;
    const Eigen::Isometry3d X_WC = CameraPose(robot, q);
    const bool new_frame = IsFrameStep(step, config.camera_rate, config.control_rate);
    if (new_frame) {
      result.last = ObserveScene(&camera, X_WC, config.segmentation, t, &ooi, &obstacles);
      if (step == 0) result.first = result.last;
      task.setPoints(ooi, obstacles);
      ++result.frames;
    }
    const Eigen::Vector3d p_r_C = X_WC.inverse() * scene.roi_center_W;
    task.setRoiCenter(p_r_C);
    task.computeControlLaw();
    const JointCommand joints = ComputeJointVelocity(robot, q, task.twist());
    if (on_step) {
      on_step(ClosedLoopStep{t, q, joints, X_WC, task, p_r_C.norm(), new_frame,
                             cv::countNonZero(result.last.frame.ooi_mask),
                             cv::countNonZero(result.last.segmentation)});
    }
    if (step == max_steps || settle.Update(step, task.twist().norm())) break;
    ApplyJointCommand(robot, joints, dt, &q);
  }
  result.steps = step;
  result.settled = settle.settled();
  result.duration = result.settled ? settle.quiet_since() * dt : config.t_max;
  // The summary is that of the last row: the last frame and the final pose
  // (the loop stops before moving the joints again).
  const Eigen::Isometry3d X_WC = CameraPose(robot, q);
  const Eigen::Vector3d p_r_C = X_WC.inverse() * scene.roi_center_W;
  result.final_dist_roi = p_r_C.norm();
  result.final_theta = ComputeRegionReaching(params.reaching, p_r_C).theta;
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

struct RunWriter::Impl {
  std::string dir;
  std::ofstream csv;
};

RunWriter::RunWriter(const std::string& dir) : impl_(std::make_unique<Impl>()) {
  impl_->dir = dir;
  std::filesystem::create_directories(dir);
  impl_->csv.open(dir + "/run.csv");
  UNVEIL_THROW_UNLESS(impl_->csv.good(), dir << "/run.csv: cannot open for writing");
  impl_->csv << std::setprecision(17)
             << "t,q1,q2,q3,q4,q5,q6,px,py,pz,qw,qx,qy,qz,n_ooi,n_obstacle,dist_roi,theta,"
                "vx,vy,vz,wx,wy,wz,active_pairs,min_r_hat,visible_ooi_px,segmented_ooi_px,"
                "new_frame,status,sigma_min,joint_speed_scale,at_position_limit\n";
}

RunWriter::~RunWriter() = default;

RunRow RowOf(const ClosedLoopStep& s) {
  const UnveilDiagnostics& d = s.task.diagnostics();
  RunRow row;
  row.t = s.t;
  row.q = s.q;
  row.X_WC = s.X_WC;
  row.n_ooi = d.n;
  row.n_obstacle = d.m;
  row.active_pairs = d.active_pairs;
  row.dist_roi = s.dist_roi;
  row.theta = d.theta;
  row.min_r_hat = d.min_r_hat;
  row.twist = s.task.twist();
  row.visible_ooi_px = s.visible_ooi_px;
  row.segmented_ooi_px = s.segmented_ooi_px;
  row.new_frame = s.new_frame;
  row.status = ToString(d.status);
  row.joints = s.joints;
  return row;
}

void RunWriter::Row(const RunRow& s) {
  std::ostream& out = impl_->csv;
  const Eigen::Vector3d p = s.X_WC.translation();
  const Eigen::Quaterniond r(s.X_WC.linear());
  out << s.t;
  for (int i = 0; i < 6; ++i) out << ',' << s.q[i];
  out << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << r.w() << ',' << r.x() << ',' << r.y()
      << ',' << r.z() << ',' << s.n_ooi << ',' << s.n_obstacle << ',' << s.dist_roi << ',' << s.theta;
  for (int i = 0; i < 6; ++i) out << ',' << s.twist[i];
  out << ',' << s.active_pairs << ',';
  if (std::isfinite(s.min_r_hat)) {
    out << s.min_r_hat;
  } else {
    out << "inf";
  }
  out << ',' << s.visible_ooi_px << ',' << s.segmented_ooi_px << ',' << (s.new_frame ? 1 : 0) << ','
      << s.status << ',' << s.joints.sigma_min << ',' << s.joints.speed_scale << ','
      << (s.joints.at_position_limit ? 1 : 0) << '\n';
}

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

void RunWriter::Finish(const ClosedLoopConfig& config, const ClosedLoopResult& r) {
  impl_->csv.flush();
  UNVEIL_THROW_UNLESS(impl_->csv.good(), impl_->dir << "/run.csv: write failed");
  WriteOverlay(impl_->dir + "/initial.png", r.first);
  WriteOverlay(impl_->dir + "/final.png", r.last);
  UnveilTaskParams p = config.task;
  p.reaching.roi_radius = config.scene.roi_radius;
  const Eigen::Isometry3d& X = config.scene.X_EC;
  const Eigen::Quaterniond q(X.linear());
  const RaycastCameraParams& c = config.scene.camera;
  const RedSegmentationParams& g = config.segmentation;
  std::ofstream json(impl_->dir + "/run.json");
  json << std::setprecision(17) << "{\n"
       << "  \"scene\": " << JsonString(config.scene.path) << ",\n"
       << "  \"camera_mount\": {\"position\": [" << X.translation().x() << ", " << X.translation().y()
       << ", " << X.translation().z() << "], \"quaternion_wxyz\": [" << q.w() << ", " << q.x() << ", "
       << q.y() << ", " << q.z() << "]},\n"
       << "  \"camera\": {\"width\": " << c.width << ", \"height\": " << c.height << ", \"fx\": "
       << c.intrinsics.fx << ", \"fy\": " << c.intrinsics.fy << ", \"cx\": " << c.intrinsics.cx
       << ", \"cy\": " << c.intrinsics.cy << ", \"stride\": " << c.stride << ", \"min_depth\": "
       << c.min_depth << ", \"max_depth\": " << c.max_depth << ", \"depth_noise\": " << c.depth_noise
       << ", \"color_noise\": " << c.color_noise << ", \"seed\": " << c.seed << "},\n"
       << "  \"segmentation\": {\"hue_low_max\": " << g.hue_low_max << ", \"hue_high_min\": "
       << g.hue_high_min << ", \"saturation_min\": " << g.saturation_min << ", \"value_min\": "
       << g.value_min << ", \"open_kernel\": " << g.open_kernel << ", \"close_kernel\": "
       << g.close_kernel << ", \"min_blob_area\": " << g.min_blob_area << "},\n"
       << "  \"parameters\": {\n"
       << "    \"camera_rate\": " << config.camera_rate << ",\n"
       << "    \"control_rate\": " << config.control_rate << ",\n"
       << "    \"t_max\": " << config.t_max << ",\n"
       << "    \"settle_threshold\": " << config.settle_threshold << ",\n"
       << "    \"settle_hold\": " << config.settle_hold << ",\n"
       << TaskParametersJson(p) << "  },\n"
       << "  \"summary\": {\"ooi_points_start\": " << r.first.n_ooi << ", \"ooi_points_end\": " << r.last.n_ooi
       << ", \"ooi_pixels_start\": " << cv::countNonZero(r.first.frame.ooi_mask)
       << ", \"ooi_pixels_end\": " << cv::countNonZero(r.last.frame.ooi_mask)
       << ", \"final_distance_roi\": " << r.final_dist_roi << ", \"final_theta\": " << r.final_theta
       << ", \"duration_s\": " << r.duration << ", \"settled\": " << (r.settled ? "true" : "false")
       << ", \"frames\": " << r.frames << ", \"steps\": " << r.steps << ", \"wall_time_s\": " << r.wall_time_s
       << "}\n}\n";
  UNVEIL_THROW_UNLESS(json.good(), impl_->dir << "/run.json: write failed");
}

}  // namespace unveil
