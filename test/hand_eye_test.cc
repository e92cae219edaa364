#include "lib/calibration/hand_eye.h"

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "lib/calibration/hand_eye_file.h"
#include "lib/common/check.h"
#include "test/pose_errors.h"

namespace unveil {
namespace {

constexpr double kDeg = M_PI / 180.0;
using test::RotationError;
using test::TranslationError;

Eigen::Isometry3d Pose(const Eigen::Vector3d& t, const Eigen::Vector3d& rotation_vector) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (rotation_vector.norm() > 0.0) {
    X.linear() = Eigen::AngleAxisd(rotation_vector.norm(), rotation_vector.normalized()).toRotationMatrix();
  }
  X.translation() = t;
  return X;
}

// A D435 on a bracket: 4 cm above the flange's axis, 6 cm out, turned.
Eigen::Isometry3d TrueMount() { return Pose({0.04, -0.01, 0.06}, {0.05, -0.08, 1.6}); }

// A target on the table, and n flange poses 0.35-0.45 m above it whose
// camera looks at it, tilted by up to `tilt` about random axes.
struct Bench {
  Eigen::Isometry3d X_EC, X_BT;
  std::vector<HandEyePair> pairs;
};

Bench Draw(int n, double tilt, double noise_m, double noise_rad, unsigned seed,
           const Eigen::Isometry3d& X_EC = TrueMount()) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  Bench s;
  s.X_EC = X_EC;
  s.X_BT = Pose({0.5, 0.1, 0.0}, {0.0, 0.0, 0.3});
  for (int i = 0; i < n; ++i) {
    // The camera: above the target, looking down (its z toward −z of the
    // base), tilted, then placed 0.35-0.45 m from the target along its axis.
    const Eigen::Vector3d tilt_axis(u(rng), u(rng), u(rng));
    Eigen::Isometry3d X_BC = Pose(Eigen::Vector3d::Zero(), tilt * u(rng) * tilt_axis.normalized());
    X_BC.linear() = X_BC.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const double distance = 0.4 + 0.05 * u(rng);
    X_BC.translation() = s.X_BT.translation() - distance * X_BC.linear().col(2) +
                         Eigen::Vector3d(0.02 * u(rng), 0.02 * u(rng), 0.0);
    HandEyePair p;
    p.X_BE = X_BC * s.X_EC.inverse();
    p.X_CT = X_BC.inverse() * s.X_BT;
    // The detector's error.
    const Eigen::Isometry3d error =
        Pose(noise_m * Eigen::Vector3d(g(rng), g(rng), g(rng)), noise_rad * Eigen::Vector3d(g(rng), g(rng), g(rng)));
    p.X_CT = p.X_CT * error;
    s.pairs.push_back(p);
  }
  return s;
}


TEST(HandEye, RecoversAnExactMount) {
  const Bench s = Draw(8, 25 * kDeg, 0.0, 0.0, 1);
  const HandEyeResult r = CalibrateHandEye(s.pairs);
  EXPECT_LT(TranslationError(r.X_EC, s.X_EC), 1e-6);
  EXPECT_LT(RotationError(r.X_EC, s.X_EC), 1e-6);
  EXPECT_LT(TranslationError(r.residuals.X_BT, s.X_BT), 1e-6);
  EXPECT_LT(r.residuals.translation_max, 1e-6);
  EXPECT_LT(r.residuals.rotation_max, 1e-6);
}

// 15 poses, the target's pose in the camera off by 0.25 mm and 0.025°
// (one sigma per axis, about what a 10 cm AprilTag at 0.4 m gives at
// 0.1 px of corner noise): the mount to < 1 mm and < 0.1°, over ten draws.
// (At 0.5 mm and 0.05° the error is 0.4-1.5 mm: more poses, or wider
// tilts, are what a noisier target needs.)
TEST(HandEye, FifteenNoisyPosesGiveTheMountToAMillimetreAndATenthOfADegree) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Bench s = Draw(15, 40 * kDeg, 0.00025, 0.025 * kDeg, seed);
    const HandEyeResult r = CalibrateHandEye(s.pairs);
    EXPECT_LT(TranslationError(r.X_EC, s.X_EC), 0.001) << "seed " << seed;
    EXPECT_LT(RotationError(r.X_EC, s.X_EC), 0.1 * kDeg) << "seed " << seed;
    // The residuals measure the detector's error, not zero.
    EXPECT_GT(r.residuals.translation_rms, 5e-5) << "seed " << seed;
    EXPECT_LT(r.residuals.translation_rms, 0.001) << "seed " << seed;
  }
}

// A camera whose mount is 5 mm and 1° off the one a file gives: the
// calibration tells the difference, to the same millimetre and tenth of a
// degree, and the file's mount places the target less consistently.
TEST(HandEye, APerturbedMountIsTold) {
  const Eigen::Isometry3d nominal = TrueMount();
  const Eigen::Isometry3d perturbation = Pose({0.005, 0.0, 0.0}, {0.0, 1.0 * kDeg, 0.0});
  const Bench s = Draw(15, 40 * kDeg, 0.00025, 0.025 * kDeg, 3, nominal * perturbation);
  const HandEyeResult r = CalibrateHandEye(s.pairs);
  const Eigen::Isometry3d found = nominal.inverse() * r.X_EC;  // the perturbation, as calibrated
  EXPECT_LT(TranslationError(found, perturbation), 0.001);
  EXPECT_LT(RotationError(found, perturbation), 0.1 * kDeg);
  EXPECT_GT(TranslationError(r.X_EC, nominal), 0.004);
  EXPECT_GT(RotationError(r.X_EC, nominal), 0.9 * kDeg);
  const HandEyeResiduals of_the_file = MountResiduals(s.pairs, nominal);
  EXPECT_GT(of_the_file.translation_rms, 2.0 * r.residuals.translation_rms);
  EXPECT_GT(of_the_file.rotation_rms, 2.0 * r.residuals.rotation_rms);
}

TEST(HandEye, RefusesTooFewPairsAndMotionsAboutOneAxis) {
  const Bench s = Draw(2, 25 * kDeg, 0.0, 0.0, 1);
  try {
    CalibrateHandEye(s.pairs);
    ADD_FAILURE() << "2 pairs were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("need at least 3 pairs (flange pose, target pose), got 2"), std::string::npos)
        << e.what();
  }
  // Every pose the first one turned about the base's z: the mount's offset
  // along that axis cannot be told.
  Bench one_axis = Draw(1, 0.0, 0.0, 0.0, 1);
  const HandEyePair first = one_axis.pairs.front();
  for (int i = 1; i < 6; ++i) {
    const Eigen::Isometry3d turn = Pose(Eigen::Vector3d::Zero(), {0.0, 0.0, 0.2 * i});
    HandEyePair p;
    p.X_BE = turn * first.X_BE;
    p.X_CT = (p.X_BE * one_axis.X_EC).inverse() * one_axis.X_BT;
    one_axis.pairs.push_back(p);
  }
  try {
    CalibrateHandEye(one_axis.pairs);
    ADD_FAILURE() << "motions about one axis were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("one axis"), std::string::npos) << e.what();
  }
}

TEST(HandEye, ResidualsNeedAPair) { EXPECT_THROW(MountResiduals({}, TrueMount()), InputError); }

// A pairs file reads back as written (joints through the UR5e's
// kinematics, flange poses as given) and a bad one gets one line naming
// the file, the line and the field.
class PairsFile : public ::testing::Test {
 protected:
  std::string path_ = (std::filesystem::temp_directory_path() /
                       ("hand_eye_pairs_" + std::to_string(::getpid()) + ".yaml")).string();
  void TearDown() override { std::filesystem::remove(path_); }
  std::string ErrorOf(const std::string& text) {
    std::ofstream(path_) << text;
    try {
      LoadHandEyePairs(path_);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }
};

TEST_F(PairsFile, ReadsBackAsWritten) {
  HandEyePairsFile file;
  file.intrinsics.fx = 600.5;
  file.board = {7, 4, 0.03};
  for (int i = 0; i < 3; ++i) {
    HandEyePose pose;
    pose.image = "view_" + std::to_string(i) + ".png";
    if (i == 1) {
      pose.X_BE = Pose({0.3, -0.2, 0.5}, {0.1, 2.0, -0.4});
      pose.image = "view 1, at: #2 {x}.png";  // read back as itself
    } else {
      pose.joints = Joints(0.1 * i, -1.2, 1.5, -0.4, -1.6, 0.2);
      pose.X_BE = FlangePose(Ur5eModel(), *pose.joints);
    }
    file.poses.push_back(pose);
  }
  SaveHandEyePairs(path_, file);
  const HandEyePairsFile back = LoadHandEyePairs(path_);
  EXPECT_EQ(back.intrinsics.fx, 600.5);
  EXPECT_EQ(back.board.cols, 7);
  EXPECT_EQ(back.board.rows, 4);
  EXPECT_EQ(back.board.square, 0.03);
  ASSERT_EQ(back.poses.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.poses[i].image, file.poses[i].image);
    EXPECT_EQ(back.poses[i].image_path,
              (std::filesystem::path(path_).parent_path() / file.poses[i].image).string());
    EXPECT_EQ(back.poses[i].joints.has_value(), i != 1);
    // Joints exactly; a flange pose to its file's micrometre and 1e-4°.
    EXPECT_LT(TranslationError(back.poses[i].X_BE, file.poses[i].X_BE), i == 1 ? 1e-6 : 1e-12);
    EXPECT_LT(RotationError(back.poses[i].X_BE, file.poses[i].X_BE), i == 1 ? 1e-4 * kDeg : 1e-12);
  }
}

// UR's controller reports the TCP as [x, y, z, rx, ry, rz]: a rotation
// vector, read as such.
TEST_F(PairsFile, ReadsUrTcpPoses) {
  std::ofstream(path_) << "intrinsics: {fx: 910, fy: 910, cx: 640, cy: 360}\n"
                          "board: {inner_corners: [9, 6], square: 0.02}\n"
                          "poses:\n"
                          "  - {tcp_pose: [0.3, -0.2, 0.5, 0, 3.14159, 0], image: a.png}\n"
                          "  - {tcp_pose: [0.3, -0.2, 0.5, 0.1, 2.0, -0.4], image: b.png}\n"
                          "  - {tcp_pose: [0.1, 0.2, 0.3, 0, 0, 0], image: c.png}\n";
  const HandEyePairsFile file = LoadHandEyePairs(path_);
  ASSERT_EQ(file.poses.size(), 3u);
  EXPECT_LT(TranslationError(file.poses[1].X_BE, Pose({0.3, -0.2, 0.5}, {0.1, 2.0, -0.4})), 1e-15);
  EXPECT_LT(RotationError(file.poses[1].X_BE, Pose({0.3, -0.2, 0.5}, {0.1, 2.0, -0.4})), 1e-12);
  EXPECT_NEAR(file.poses[0].X_BE.rotation()(2, 2), -1.0, 1e-9);  // turned half round about y
  EXPECT_TRUE(file.poses[2].X_BE.rotation().isIdentity());
  EXPECT_FALSE(file.poses[2].joints.has_value());
}

TEST_F(PairsFile, BadFieldsAreNamed) {
  const std::string head = "intrinsics: {fx: 910, fy: 910, cx: 640, cy: 360}\nboard: {inner_corners: [9, 6], square: 0.02}\n";
  const std::string three = "poses:\n  - {joints: [0, -90, 90, 0, 90, 0], image: a.png}\n"
                            "  - {joints: [10, -90, 90, 0, 90, 0], image: b.png}\n"
                            "  - {joints: [0, -80, 90, 0, 90, 0], image: c.png}\n";
  EXPECT_NE(ErrorOf(head + "poses:\n  - {joints: [0, -90, 90, 0, 90, 0], image: a.png}\n").find(":4: poses: need at least 3"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + three + "  - {image: d.png}\n").find(":7: poses[3]: give one of joints, flange or tcp_pose, got 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + three + "  - {joints: [1, 2, 3], image: d.png}\n").find(":7: poses[3]: joints: expected a list of 6 numbers"),
            std::string::npos);
  EXPECT_NE(ErrorOf("intrinsics: {fx: 910, fy: 910, cx: 640}\n").find(":1: intrinsics: missing field 'cy'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("intrinsics: {fx: 910, fy: 910, cx: 640, cy: 360}\nboard: {inner_corners: [8, 6], square: 0.02}\n" + three)
                .find(":2: chessboard: inner_corners must be one odd and one even"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + three + "  - {joints: [0, -90, 90, 0, 90, 0], tcp_pose: [0, 0, 0, 0, 0, 0], image: d.png}\n")
                .find(":7: poses[3]: give one of joints, flange or tcp_pose, got 2"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + three + "extra: 1\n").find(":7: pairs file: unknown field 'extra'"), std::string::npos);
}

}  // namespace
}  // namespace unveil
