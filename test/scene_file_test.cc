#include "sim/scene_file.h"

#include <filesystem>
#include <fstream>
#include <functional>

#include <gtest/gtest.h>

#include "test/error_message.h"

#include "test/temp_path.h"

#include "lib/common/check.h"
#include "lib/common/yaml_reader.h"

namespace unveil {
namespace {

const std::string kVine = UNVEIL_DATA_DIR "/scenes/vine.yaml";

TEST(SceneFile, VineLoads) {
  const SceneDescription s = LoadSceneFile(kVine);
  int ooi = 0, leaves = 0;
  for (const auto& p : s.geometry.primitives) {
    ooi += p.ooi ? 1 : 0;
    leaves += p.shape == PrimitiveShape::kDisc ? 1 : 0;
  }
  EXPECT_EQ(ooi, 1);
  EXPECT_GE(leaves, 2);
  EXPECT_EQ(s.roi_radius, 0.5);
  EXPECT_EQ(s.camera.stride, 5);
  EXPECT_EQ(s.camera.engine, RayEngine::kAnalytic);  // the default: the file names none
  // The start pose is outside the ROI, looking at its centre.
  const Eigen::Isometry3d X_WC = CameraPose(RobotOf(s), s.start_joints);
  const Eigen::Vector3d p_r_C = X_WC.inverse() * s.roi_center_W;
  EXPECT_GT(p_r_C.norm(), s.roi_radius);
  EXPECT_GT(p_r_C.normalized().z(), 0.999);
}

TEST(SceneFile, RpyIsFixedAxesXYZ) {
  // yaw 90 maps x to y; pitch 90 maps z to x; roll 90 maps y to z.
  EXPECT_TRUE((RotationFromRpyDegrees({0, 0, 90}) * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE((RotationFromRpyDegrees({0, 90, 0}) * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE((RotationFromRpyDegrees({90, 0, 0}) * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ()));
}

TEST(SceneFile, RpyReadsBackFromItsRotation) {
  for (const Eigen::Vector3d& rpy : {Eigen::Vector3d(10, -20, 30), Eigen::Vector3d(-170, 80, 175),
                                    Eigen::Vector3d(0.5, -0.6, 0.3), Eigen::Vector3d(179, -89, -179)}) {
    const Eigen::Vector3d back = RpyDegreesFromRotation(RotationFromRpyDegrees(rpy));
    EXPECT_LT((back - rpy).norm(), 1e-9) << rpy.transpose() << " read back as " << back.transpose();
  }
  // At pitch ±90° only the rotation is kept (roll 0).
  for (const double pitch : {90.0, -90.0}) {
    const Eigen::Matrix3d R = RotationFromRpyDegrees({30, pitch, 50});
    const Eigen::Vector3d back = RpyDegreesFromRotation(R);
    EXPECT_DOUBLE_EQ(back.x(), 0.0);
    EXPECT_TRUE(RotationFromRpyDegrees(back).isApprox(R, 1e-9)) << back.transpose();
  }
}

class BadScene : public ::testing::Test {
 protected:
  std::string ErrorOf(const std::string& text) {
    std::ofstream(path_) << text;
    return ErrorMessageOf([&] { LoadSceneFile(path_); });
  }
  void TearDown() override { std::filesystem::remove(path_); }
  const std::string head_ =
      "roi: {center: [0, 0, 0], radius: 0.5}\n"
      "robot: {start_joints: [0, -90, 90, -90, -90, 0]}\n"
      "camera: {stride: 5}\n"
      "primitives:\n";
  std::string path_ = TempPath("unveil_bad_scene", ".yaml");
};

TEST_F(BadScene, CameraEngineIsRead) {
  std::ofstream(path_) << head_ << "  - {name: s, shape: sphere, radius: 0.1, ooi: true}\n";
  EXPECT_EQ(LoadSceneFile(path_).camera.engine, RayEngine::kAnalytic);
  std::ofstream(path_) << "roi: {center: [0, 0, 0], radius: 0.5}\nrobot: {start_joints: [0, -90, 90, -90, -90, 0]}\n"
                       << "camera: {stride: 5, engine: bullet}\nprimitives:\n"
                       << "  - {name: s, shape: sphere, radius: 0.1, ooi: true}\n";
  EXPECT_EQ(LoadSceneFile(path_).camera.engine, RayEngine::kBullet);
}

TEST_F(BadScene, ErrorsNameFileLineAndField) {
  EXPECT_EQ(ErrorOf(head_ + "  - {name: stalk, shape: cylinder, radius: 0.004, half_length: 0.02, ooi: true}\n"),
            "no error");
  EXPECT_EQ(ErrorOf(head_ + "  - {name: s, shape: cylinder, radius: 0.004, half_length: 0.02, ooi: true}\n"
                            "  - {name: leaf_1, shape: disc, semi_axes: [0.05, -1]}\n"),
            path_ + ":6: primitives[1] 'leaf_1': semi-axis y must be > 0, got -1");
  EXPECT_EQ(ErrorOf(head_ + "  - {name: s, shape: cone, radius: 0.1, ooi: true}\n"),
            path_ + ":5: primitives[0] 's': shape must be sphere, box, cylinder, capsule or disc, got 'cone'");
  EXPECT_EQ(ErrorOf(head_ + "  - {name: s, shape: sphere, radius: big, ooi: true}\n"),
            path_ + ":5: primitives[0] 's': radius: expected a number, got 'big'");
  EXPECT_EQ(ErrorOf(head_ + "  - {name: s, shape: sphere, radius: 0.1, colour: [1, 0, 0], ooi: true}\n"),
            path_ + ":5: primitives[0] 's': unknown field 'colour'");
  EXPECT_EQ(ErrorOf(head_ + "  - {name: s, shape: sphere, radius: 0.1}\n"),
            path_ + ":5: primitives: none is marked ooi: true");
  EXPECT_EQ(ErrorOf(head_ + "  - {name: s, shape: box, half_extents: [1, 2], ooi: true}\n"),
            path_ + ":5: primitives[0] 's': half_extents: expected a list of 3 numbers");
  EXPECT_EQ(ErrorOf("roi: {center: [0, 0, 0], radius: -1}\n"), path_ + ":1: roi: radius must be > 0, got -1");
  EXPECT_EQ(ErrorOf("roi: {center: [0, 0, 0], radius: 0.5}\nrobot: {start_joints: [0, 0, 200, 0, 0, 0]}\n"),
            path_ + ":2: robot: start_joints: joint 3 is outside its limits, got 200 deg");
  EXPECT_EQ(ErrorOf("roi: {radius: 0.5}\n"), path_ + ":1: roi: missing field 'center'");
  EXPECT_EQ(ErrorOf("roi: [1, 2"), path_ + ":1: not valid YAML: end of sequence flow not found");
  EXPECT_EQ(ErrorOf("roi: 5\n"), path_ + ":1: roi: expected a map of fields");
  EXPECT_EQ(ErrorOf("roi: {center: [0, 0, 0], radius: 0.5}\nrobot: {base: {positon: [0, 0, 1]}, "
                    "start_joints: [0, 0, 0, 0, 0, 0]}\n"),
            path_ + ":2: robot: base: unknown field 'positon'");
  EXPECT_EQ(ErrorOf("roi: {center: [0, 0, 0], radius: 0.5}\nrobot: {start_joints: [0, 0, 0, 0, 0, 0]}\n"
                    "camera: {width: 1e12}\n"),
            path_ + ":3: camera: width must be an integer in [1, 8192], got 1e12");
  EXPECT_EQ(ErrorOf("roi: {center: [0, 0, 0], radius: 0.5}\nrobot: {start_joints: [0, 0, 0, 0, 0, 0]}\n"
                    "camera: {engine: optix}\n"),
            path_ + ":3: camera: engine must be analytic, bullet or embree, got 'optix'");
  EXPECT_EQ(ErrorOf(head_ + "  - {name: [a, b], shape: sphere, radius: 0.1, ooi: true}\n"),
            path_ + ":5: primitives[0]: name: expected a name");
  // A key given twice is refused, at any depth, with both lines (the second
  // would otherwise be silently ignored).
  EXPECT_EQ(ErrorOf(head_ + "  - {name: s, shape: sphere, radius: 0.1, ooi: true}\n"
                            "roi: {center: [0, 0, 1], radius: 0.4}\n"),
            path_ + ":6: 'roi' is given twice (first on line 1)");
  EXPECT_EQ(ErrorOf(head_ + "  - {name: s, shape: sphere, radius: 0.1, radius: 0.2, ooi: true}\n"),
            path_ + ":5: 'radius' is given twice (first on line 5)");
}

// The cell's safety planes: read with a unit normal, and a bad one named.
TEST_F(BadScene, SafetyPlanesAreRead) {
  const std::string robot_start = "roi: {center: [0, 0, 0], radius: 0.5}\nrobot: {start_joints: [0, -90, 90, -90, -90, 0], ";
  const std::string rest = "}\ncamera: {stride: 5}\nprimitives:\n  - {name: s, shape: sphere, radius: 0.1, ooi: true}\n";
  std::ofstream(path_) << robot_start << "safety_planes: [{point: [0, 0, -0.01], normal: [0, 0, 2]}, "
                       << "{point: [1.4, 0, 0], normal: [-1, 0, 0]}]" << rest;
  const SceneDescription s = LoadSceneFile(path_);
  ASSERT_EQ(s.safety_planes.size(), 2u);
  EXPECT_EQ(s.safety_planes[0].point_W, Eigen::Vector3d(0, 0, -0.01));
  EXPECT_EQ(s.safety_planes[0].normal_W, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(s.safety_planes[1].normal_W, -Eigen::Vector3d::UnitX());
  EXPECT_EQ(ErrorOf(robot_start + "safety_planes: [{point: [0, 0, 0], normal: [0, 0, 0]}]" + rest),
            path_ + ":2: robot: safety_planes[0]: normal must not be zero, got [0 0 0]");
  EXPECT_EQ(ErrorOf(robot_start + "safety_planes: [{point: [0, 0], normal: [0, 0, 1]}]" + rest),
            path_ + ":2: robot: safety_planes[0]: point: expected a list of 3 numbers");
  EXPECT_EQ(ErrorOf(robot_start + "safety_planes: [{normal: [0, 0, 1]}]" + rest),
            path_ + ":2: robot: safety_planes[0]: missing field 'point'");
  EXPECT_EQ(ErrorOf(robot_start + "safety_planes: [{point: [0, 0, 0], normal: [0, 0, 1], side: up}]" + rest),
            path_ + ":2: robot: safety_planes[0]: unknown field 'side'");
  EXPECT_EQ(ErrorOf(robot_start + "safety_planes: {point: [0, 0, 0]}" + rest),
            path_ + ":2: robot: safety_planes: expected a list of {point, normal}");
}

}  // namespace
}  // namespace unveil
