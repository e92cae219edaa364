#include "sim/study/closed_loop.h"
#include "sim/study/run_files.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "test/temp_path.h"
#include <opencv2/core.hpp>

namespace unveil {
namespace {

// The vine experiment end to end through the real pipeline: the stalk, all
// but hidden at the start, is unveiled; the camera reaches the ROI and
// centres it; the commanded twist respects the task's limits and the joints
// their speed limit.
TEST(ClosedLoop, VineIsUnveiled) {
  ClosedLoopConfig config;
  config.scene = LoadSceneFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
  config.t_max = 8.0;
  const Ur5eModel robot = RobotOf(config.scene);
  double max_v = 0.0, max_w = 0.0, max_qdot = 0.0;
  Joints previous = config.scene.start_joints;
  double previous_t = 0.0;
  // Tracking: the camera's actual displacement over a step against the
  // commanded linear velocity (in the world), where it is not tiny.
  std::vector<double> angles_deg;
  Eigen::Vector3d last_p = Eigen::Vector3d::Zero(), last_v_W = Eigen::Vector3d::Zero();
  const ClosedLoopResult r = RunClosedLoop(config, [&](const StepRecord& s) {
    const Eigen::Vector3d p = s.X_WC.translation();
    if (s.t > 0 && last_v_W.norm() > 1e-2) {
      const Eigen::Vector3d moved = p - last_p;
      angles_deg.push_back(std::acos(std::clamp(moved.normalized().dot(last_v_W.normalized()), -1.0, 1.0)) * 180 / M_PI);
    }
    last_p = p;
    last_v_W = s.X_WC.linear() * s.twist.head<3>();
    max_v = std::max(max_v, s.twist.head<3>().norm());
    max_w = std::max(max_w, s.twist.tail<3>().norm());
    if (s.t > previous_t) max_qdot = std::max(max_qdot, ((s.arm->q - previous) / (s.t - previous_t)).cwiseAbs().maxCoeff());
    previous = s.arm->q;
    previous_t = s.t;
  });
  std::printf("stalk points %d -> %d, OOI pixels %d -> %d, distance %.3f m, theta %.4f, %s at %.2f s\n",
              r.first.n_ooi, r.last.n_ooi, cv::countNonZero(r.first.frame.ooi_mask),
              cv::countNonZero(r.last.frame.ooi_mask), r.loop.final_pose.dist_roi, r.loop.final_pose.theta,
              r.loop.settled ? "settled" : "unsettled", r.loop.duration);
  // A few stalk points at the start: 9 of the ~50 pixels of the unoccluded
  // stalk (the analytic camera; Bullet's thinner stalk showed 3).
  EXPECT_LE(r.first.n_ooi, 12);
  EXPECT_GE(r.last.n_ooi, 4 * std::max(1, r.first.n_ooi));  // clearly more at the end
  EXPECT_LE(r.loop.final_pose.dist_roi, config.scene.roi_radius + 0.01);
  EXPECT_LT(r.loop.final_pose.theta, 0.02);
  EXPECT_LE(max_v, config.task.max_linear_speed + 1e-9);
  EXPECT_LE(max_w, config.task.max_angular_speed + 1e-9);
  EXPECT_LE(max_qdot, robot.max_joint_speed + 1e-6);
  // The arm follows the commanded twist: the camera moves within a few
  // degrees of the commanded direction on 95 % of the steps.
  ASSERT_GT(angles_deg.size(), 100u);
  std::sort(angles_deg.begin(), angles_deg.end());
  const double p95 = angles_deg[angles_deg.size() * 95 / 100];
  std::printf("tracking: 95th percentile of the direction error %.2f deg over %zu steps\n", p95, angles_deg.size());
  EXPECT_LT(p95, 5.0);
  // The segmentation finds what the camera sees of the stalk.
  EXPECT_NEAR(cv::countNonZero(r.last.segmentation), cv::countNonZero(r.last.frame.ooi_mask),
              0.2 * cv::countNonZero(r.last.frame.ooi_mask) + 2);
}

// The run's files: run.json's summary is what run.csv says.
TEST(ClosedLoop, SummaryMatchesTheCsv) {
  ClosedLoopConfig config;
  config.scene = LoadSceneFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
  config.t_max = 1.0;
  const std::string dir = TempPath("unveil_run_test");
  ClosedLoopResult r;
  {
    RunRecordWriter writer(dir);
    r = RunClosedLoop(config, [&](const StepRecord& s) { writer.Row(s); });
    writer.Finish(config, r);
  }
  std::ifstream csv(dir + "/run.csv");
  std::string header, line, first_row, last_row;
  std::getline(csv, header);
  int rows = 0;
  while (std::getline(csv, line)) {
    if (rows == 0) first_row = line;
    last_row = line;
    ++rows;
  }
  EXPECT_EQ(rows, r.loop.steps + 1);
  auto column = [&](const std::string& row, const std::string& name) {
    std::vector<std::string> names, cells;
    std::string cell;
    for (std::istringstream h(header); std::getline(h, cell, ',');) names.push_back(cell);
    for (std::istringstream c(row); std::getline(c, cell, ',');) cells.push_back(cell);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) return cells.at(i);
    }
    return std::string("missing");
  };
  std::ifstream json_file(dir + "/run.json");
  const std::string json((std::istreambuf_iterator<char>(json_file)), std::istreambuf_iterator<char>());
  auto summary = [&](const std::string& key) {
    const std::size_t at = json.find("\"" + key + "\": ");
    EXPECT_NE(at, std::string::npos) << key;
    return std::stod(json.substr(at + key.size() + 4));
  };
  EXPECT_EQ(summary("ooi_points_start"), std::stod(column(first_row, "n_ooi")));
  EXPECT_EQ(summary("ooi_points_end"), std::stod(column(last_row, "n_ooi")));
  EXPECT_NEAR(summary("final_distance_roi"), std::stod(column(last_row, "dist_roi")), 1e-9);
  EXPECT_NEAR(summary("final_theta"), std::stod(column(last_row, "theta")), 1e-9);
  EXPECT_EQ(summary("steps"), r.loop.steps);
  EXPECT_EQ(summary("duration_s"), config.t_max);  // 1 s is too short to settle
  EXPECT_NE(json.find("\"settled\": false"), std::string::npos);
  // Frames at 15 Hz: 15 or 16 new_frame rows in 1 s (t = 0 included).
  int frames = 0;
  std::ifstream again(dir + "/run.csv");
  std::getline(again, line);
  while (std::getline(again, line)) frames += column(line, "new_frame") == "1";
  EXPECT_EQ(frames, 16);  // t = 0, 1/15, ..., 15/15 s
  EXPECT_NEAR(std::stod(column(last_row, "t")), r.loop.steps / config.control_rate, 1e-9);
  for (const char* image : {"/initial.png", "/final.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + image)) << image;
  }
}

}  // namespace
}  // namespace unveil
