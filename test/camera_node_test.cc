#include "lib/camera/camera_node.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lib/lcm/channels.h"
#include "lib/lcm/translators.h"
#include "test/error_message.h"

namespace unveil {
namespace {

Eigen::Isometry3d Pose(double x, double angle_z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << x, 0.5, 0.25;
  X.linear() = Eigen::AngleAxisd(angle_z, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

TEST(PoseHistory, InterpolatesBetweenTheStatesAroundATime) {
  PoseHistory history(1'000'000);
  EXPECT_TRUE(history.Add(1000, Pose(0.0, 0.0)));
  EXPECT_TRUE(history.Add(3000, Pose(0.2, 0.4)));
  EXPECT_FALSE(history.Add(3000, Pose(9.0, 0.0))) << "not after the newest";
  std::string why;
  const auto mid = history.At(1500, 50'000, &why);
  ASSERT_TRUE(mid) << why;
  EXPECT_NEAR(mid->translation().x(), 0.05, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(mid->linear()).angle(), 0.1, 1e-12) << "slerp: a quarter of the way";
  EXPECT_TRUE(history.At(3000, 50'000, &why)->isApprox(Pose(0.2, 0.4)));
  EXPECT_FALSE(history.At(3001, 50'000, &why));
  EXPECT_EQ(why, "no robot state at or after its exposure");
  EXPECT_FALSE(history.At(999, 50'000, &why));
  EXPECT_EQ(why, "older than the robot states kept");
  EXPECT_FALSE(history.At(2000, 1000, &why));
  EXPECT_EQ(why, "the robot states around its exposure are 2.000000 ms apart");
}

TEST(PoseHistory, KeepsItsSpan) {
  PoseHistory history(10'000);
  for (int k = 0; k <= 100; ++k) history.Add(1000 * k, Pose(0.001 * k, 0.0));
  std::string why;
  EXPECT_TRUE(history.At(90'000, 50'000, &why));
  EXPECT_FALSE(history.At(80'000, 50'000, &why)) << "older than the span";
}

// A 64x48 frame: a wall at 0.8 m, a red square.
StampedRgbdFrame Frame(std::int64_t utime, long long number) {
  StampedRgbdFrame f;
  f.utime = utime;
  f.number = number;
  f.frame.bgr = cv::Mat(48, 64, CV_8UC3, cv::Scalar(0, 140, 0));
  f.frame.bgr(cv::Rect(20, 10, 20, 20)).setTo(cv::Scalar(20, 20, 220));
  f.frame.depth = cv::Mat(48, 64, CV_16UC1, cv::Scalar(800));
  f.frame.intrinsics = CameraIntrinsics{50.0, 51.0, 31.5, 23.5, 0.001};
  return f;
}

struct Clouds {
  std::vector<labelled_cloud_t> messages;
  void On(const lcm::ReceiveBuffer*, const std::string&, const labelled_cloud_t* m) { messages.push_back(*m); }
};

class CameraNodeTest : public ::testing::Test {
 protected:
  CameraNodeTest() { bus_.subscribe(kCloudChannel, &Clouds::On, &clouds_); }
  void PublishState(std::int64_t utime, const Eigen::Isometry3d& X_WC) {
    RobotState state;
    state.utime = utime;
    state.X_WC = X_WC;
    const robot_state_t m = ToRobotStateMessage(state);
    bus_.publish(kRobotStateChannel, &m);
  }
  void Drain() {
    while (bus_.handleTimeout(0) > 0) {
    }
  }
  lcm::LCM bus_{"memq://"};
  Clouds clouds_;
};

TEST_F(CameraNodeTest, PublishesEachCloudWithThePoseAtItsExposure) {
  CameraNodeConfig config;
  config.cloud.stride = 1;
  std::int64_t now = 10'000'000;
  CameraNode node(&bus_, config, [&now] { return now; });
  PublishState(1'000'000, Pose(0.0, 0.0));
  PublishState(1'002'000, Pose(0.02, 0.2));
  const CameraFrameRecord r = node.Handle(Frame(1'001'000, 7));
  Drain();
  ASSERT_TRUE(r.published_utime) << r.dropped;
  ASSERT_EQ(clouds_.messages.size(), 1u);
  std::string why;
  const auto cloud = FromCloudMessage(clouds_.messages[0], &why);
  ASSERT_TRUE(cloud) << why;
  EXPECT_EQ(cloud->utime, 1'001'000);
  EXPECT_EQ(cloud->frame, 7);
  EXPECT_NEAR(cloud->X_WC.translation().x(), 0.01, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(cloud->X_WC.linear()).angle(), 0.1, 1e-9);
  EXPECT_EQ(cloud->width, 64);
  EXPECT_EQ(cloud->height, 48);
  EXPECT_EQ(cloud->intrinsics.fx, 50.0);
  // 64x48 pixels at 0.8 m; the square's 400 pixels OOI but its 4 corners,
  // which the segmentation's opening (a 3x3 cross) removes.
  EXPECT_EQ(cloud->points.ooi_C.cols() + cloud->points.obstacle_C.cols(), 64 * 48);
  EXPECT_EQ(cloud->points.ooi_C.cols(), 396);
  EXPECT_EQ(r.ooi_points, 396);
  EXPECT_NEAR(cloud->points.obstacle_C.row(2).maxCoeff(), 0.8, 1e-6);
}

TEST_F(CameraNodeTest, DropsAFrameNoStateFollowsAndCountsTheLostOnes) {
  CameraNodeConfig config;
  config.pose_wait = 0.005;
  CameraNode node(&bus_, config);
  const std::int64_t t = HostUtime();
  PublishState(t - 10'000, Pose(0.0, 0.0));
  const CameraFrameRecord late = node.Handle(Frame(t, 1));  // waits 5 ms of the host's clock for a state
  EXPECT_FALSE(late.published_utime);
  EXPECT_EQ(late.dropped, "no pose: no robot state at or after its exposure");
  PublishState(t + 1000, Pose(0.0, 0.0));
  const CameraFrameRecord next = node.Handle(Frame(t, 4));
  EXPECT_TRUE(next.published_utime) << next.dropped;
  EXPECT_EQ(next.lost, 2) << "frames 2 and 3 never came";
  EXPECT_EQ(node.counters().lost, 2);
  EXPECT_EQ(node.counters().dropped, 1);
  EXPECT_EQ(node.counters().published, 1);
}

TEST_F(CameraNodeTest, AFixedPoseNeedsNoRobot) {
  CameraNodeConfig config;
  config.fixed_X_WC = Pose(0.3, 1.0);
  CameraNode node(&bus_, config);
  const CameraFrameRecord r = node.Handle(Frame(5, 0));
  Drain();
  ASSERT_TRUE(r.published_utime) << r.dropped;
  ASSERT_EQ(clouds_.messages.size(), 1u);
  std::string why;
  EXPECT_TRUE(FromCloudMessage(clouds_.messages[0], &why)->X_WC.isApprox(Pose(0.3, 1.0), 1e-12));
  EXPECT_EQ(r.ooi_points + r.obstacle_points, (64 / 5 + 1) * (48 / 5 + 1)) << "the paper's stride";
}

TEST(CameraNodeConfig, RefusesBadSettings) {
  CameraNodeConfig config;
  config.pose_wait = -1.0;
  EXPECT_EQ(ErrorMessageOf([&] { config.Validate(); }), "--pose-wait must be in [0, 1] s, got -1");
}

}  // namespace
}  // namespace unveil
