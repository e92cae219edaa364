// A real depth camera's artefacts on the simulator's renders, and the
// cleaning that undoes them where v_c2 acts: on the rays to the OOI.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "lib/common/check.h"
#include "lib/controller/unveil_task.h"
#include "sim/camera_sensor.h"
#include "sim/study/closed_loop.h"
#include "sim/perception_faults.h"
#include "sim/raycast_camera.h"
#include "sim/scene_file.h"
#include "sim/ur5e_robot.h"

namespace unveil {
namespace {

ClosedLoopConfig Experiment() {
  ClosedLoopConfig c;
  c.scene = LoadSceneFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
  return c;
}

// Obstacle points within `radius` of a ray from the camera to an OOI point,
// and nearer than it: what v_c2 pushes the camera away from.
int OnRays(const Points3& ooi, const Points3& obstacles, double radius) {
  int n = 0;
  for (Eigen::Index j = 0; j < obstacles.cols(); ++j) {
    const Eigen::Vector3d p = obstacles.col(j);
    for (Eigen::Index i = 0; i < ooi.cols(); ++i) {
      const Eigen::Vector3d q = ooi.col(i);
      const double t = p.dot(q) / q.squaredNorm();
      if (t > 0.0 && t < 1.0 && (p - t * q).norm() < radius) {
        ++n;
        break;
      }
    }
  }
  return n;
}

struct Perceived {
  Points3 ooi, obstacles;
  Twist twist, v_c2;
};

Perceived Perceive(const ClosedLoopConfig& config, const RenderedFrame& frame, const Eigen::Isometry3d& X_WC,
                   const CloudOptions& options, const PerceptionFaults* faults) {
  Perceived out;
  PerceiveFrame(frame, config.segmentation, options, &out.ooi, &out.obstacles, faults, 3);
  UnveilTask task(config.TaskParams());
  task.setRoiCenter(X_WC.inverse() * config.scene.roi_center_W);
  task.setPoints(out.ooi, out.obstacles);
  task.computeControlLaw();
  // The command as the task forms it before its low-pass filter: v_c1 and
  // v_c2 limited each on its own, then their sum (v_c2 alone is far beyond
  // the limits near an obstacle: the paper's barrier).
  const UnveilTaskParams& p = task.params();
  const double v_max = p.max_linear_speed, w_max = p.max_angular_speed;
  out.twist = SaturateTwist(SaturateTwist(task.v_c1(), v_max, w_max) + SaturateTwist(task.v_c2(), v_max, w_max),
                            v_max, w_max);
  out.v_c2 = task.v_c2();
  return out;
}

// Along the experiment's first second (the start pose and six poses of its
// run), rendered at stride 2 (640x360: a D435's depth is 848x480; at the
// simulator's stride 5 the 8 mm stalk is 2 pixels wide, all edge, and the
// range test erases it). With a D435's artefacts (flying pixels, stereo
// shadow, dropouts, z² noise), cleaned by the range test (3 %) and the
// speckle filter (4 px), at every pose:
//  - the obstacle points on the rays to the OOI are within 30 % + 30 points
//    of the clean render's; without the cleaning they are not at two poses
//    or more (where the OOI is in the open, flying pixels put up to 124
//    points on rays that have none or 7);
//  - the servo's command before its filter (v_c1 and v_c2 limited each on
//    its own, then their sum, as UnveilTask forms it) is within 0.3 m/s and
//    0.6 rad/s of the clean render's; without the cleaning it is 1 m/s off
//    at one pose (a phantom obstacle in front of an unoccluded OOI).
TEST(DepthArtefacts, CleaningRestoresTheRaysAndTheCommand) {
  const ClosedLoopConfig config = Experiment();
  ClosedLoopConfig run = config;
  std::vector<Eigen::Isometry3d> poses{CameraPose(RobotOf(config.scene), config.scene.start_joints)};
  for (double t : {0.2, 0.3, 0.45, 0.6, 0.8, 1.0}) {
    run.t_max = t;
    poses.push_back(RunClosedLoop(run).loop.X_WC);
  }
  const OcclusionFieldParams& field = config.TaskParams().occlusion;
  const double radius = field.d_c + field.d_0;
  RaycastCameraParams clean_camera = config.scene.camera;
  clean_camera.stride = 2;
  RaycastCameraParams noisy_camera = clean_camera;
  noisy_camera.depth_noise = PerceptionFaults::D435DepthNoise(noisy_camera.intrinsics.fx);
  RaycastCamera clean(config.scene.geometry, clean_camera), noisy(config.scene.geometry, noisy_camera);
  const PerceptionFaults faults = PerceptionFaults::D435Depth(7);
  const CloudOptions raw = CameraCloudOptions(clean_camera);
  CloudOptions cleaned = raw;
  cleaned.cleaning.edge_ratio = 0.03;
  cleaned.cleaning.speckle_max_area = 4;
  int raw_off_rays = 0, raw_off_command = 0;
  for (const Eigen::Isometry3d& X_WC : poses) {
    const Perceived c = Perceive(config, clean.Render(X_WC), X_WC, raw, nullptr);
    const RenderedFrame frame = noisy.Render(X_WC);
    const Perceived r = Perceive(config, frame, X_WC, raw, &faults);
    const Perceived k = Perceive(config, frame, X_WC, cleaned, &faults);
    const int on_clean = OnRays(c.ooi, c.obstacles, radius), on_raw = OnRays(r.ooi, r.obstacles, radius),
              on_cleaned = OnRays(k.ooi, k.obstacles, radius);
    const double dv = (k.twist - c.twist).head<3>().norm(), dw = (k.twist - c.twist).tail<3>().norm();
    const double raw_dv = (r.twist - c.twist).head<3>().norm(), raw_dw = (r.twist - c.twist).tail<3>().norm();
    std::printf("obstacle points on the rays: clean %d, with artefacts %d, cleaned %d (OOI points %ld, %ld, %ld); "
                "command off by %.3f m/s %.3f rad/s raw, %.3f m/s %.3f rad/s cleaned\n",
                on_clean, on_raw, on_cleaned, static_cast<long>(c.ooi.cols()), static_cast<long>(r.ooi.cols()),
                static_cast<long>(k.ooi.cols()), raw_dv, raw_dw, dv, dw);
    const double tolerance = 0.3 * on_clean + 30.0;
    EXPECT_LE(std::abs(on_cleaned - on_clean), tolerance);
    raw_off_rays += std::abs(on_raw - on_clean) > tolerance ? 1 : 0;
    EXPECT_LE(dv, 0.3);
    EXPECT_LE(dw, 0.6);
    raw_off_command += raw_dv > 0.3 || raw_dw > 0.6 ? 1 : 0;
  }
  EXPECT_GE(raw_off_rays, 2);
  EXPECT_GE(raw_off_command, 1);
}

// The stereo shadow: a near square in front of a far wall leaves a hole on
// its left, fx·B·(1/z_near − 1/z_far) pixels wide, and none on its right.
TEST(DepthArtefacts, StereoShadowIsLeftOfNearObjectsAndAsWideAsTheDisparityStep) {
  cv::Mat depth(20, 60, CV_32FC1, cv::Scalar(2.0f));
  depth(cv::Rect(30, 5, 10, 10)).setTo(0.5f);
  PerceptionFaults faults;
  faults.shadow_baseline = 0.05;
  const double fx = 200.0;  // band = 200·0.05·(1/0.5 − 1/2) = 15 px
  AddDepthHoles(faults, 0, fx, &depth);
  for (int c = 0; c < 60; ++c) {
    const bool hole = depth.at<float>(10, c) == 0.0f;
    EXPECT_EQ(hole, c >= 15 && c < 30) << c;
    EXPECT_EQ(depth.at<float>(2, c), 2.0f) << c;  // rows without the square: untouched
  }
  faults.Validate();
  faults.shadow_baseline = -1.0;
  EXPECT_THROW(faults.Validate(), InputError);
}

}  // namespace
}  // namespace unveil
