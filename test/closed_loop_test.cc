#include "sim/closed_loop.h"

#include <gtest/gtest.h>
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
  const ClosedLoopResult r = RunClosedLoop(config, [&](const ClosedLoopStep& s) {
    max_v = std::max(max_v, s.task.twist().head<3>().norm());
    max_w = std::max(max_w, s.task.twist().tail<3>().norm());
    if (s.t > previous_t) max_qdot = std::max(max_qdot, ((s.q - previous) / (s.t - previous_t)).cwiseAbs().maxCoeff());
    previous = s.q;
    previous_t = s.t;
  });
  std::printf("stalk points %d -> %d, OOI pixels %d -> %d, distance %.3f m, theta %.4f, %s at %.2f s\n",
              r.first.n_ooi, r.last.n_ooi, cv::countNonZero(r.first.frame.ooi_mask),
              cv::countNonZero(r.last.frame.ooi_mask), r.final_dist_roi, r.final_theta,
              r.settled ? "settled" : "unsettled", r.duration);
  EXPECT_LE(r.first.n_ooi, 5);                       // a few stalk points at the start
  EXPECT_GE(r.last.n_ooi, 4 * std::max(1, r.first.n_ooi));  // clearly more at the end
  EXPECT_LE(r.final_dist_roi, config.scene.roi_radius + 0.01);
  EXPECT_LT(r.final_theta, 0.02);
  EXPECT_LE(max_v, config.task.max_linear_speed + 1e-9);
  EXPECT_LE(max_w, config.task.max_angular_speed + 1e-9);
  EXPECT_LE(max_qdot, robot.max_joint_speed + 1e-6);
  // The segmentation finds what the camera sees of the stalk.
  EXPECT_NEAR(cv::countNonZero(r.last.segmentation), cv::countNonZero(r.last.frame.ooi_mask),
              0.2 * cv::countNonZero(r.last.frame.ooi_mask) + 2);
}

}  // namespace
}  // namespace unveil
