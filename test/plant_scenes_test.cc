// The plant protocols' scenes: seeded, the plant's OOI at the ROI's centre,
// the start camera in its range, aimed at the centre, the OOI at most
// visible_max visible from it, the arm clear of the plant and of itself;
// and a range no pose meets refused by name.
#include "sim/study/plant_scenes.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "lib/robot/ur5e.h"
#include "lib/robot/ur5e_bodies.h"
#include "sim/raycast_camera.h"
#include "sim/scene_collision.h"
#include "test/error_message.h"

namespace unveil {
namespace {

const SceneDescription& Base() {
  static const SceneDescription base = LoadSceneFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
  return base;
}

class PlantScenes : public ::testing::TestWithParam<PlantSpecies> {};

TEST_P(PlantScenes, StartInRangeAimedAtTheOoiAndHidingIt) {
  PlantSceneOptions options;
  options.species = GetParam();
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const SceneDescription scene = PlantScene(Base(), options, seed);
    ASSERT_EQ(scene.geometry.meshes.size(), 1u);
    EXPECT_TRUE(scene.geometry.primitives.empty());
    EXPECT_EQ(scene.camera.engine, RayEngine::kEmbree);
    const Eigen::Isometry3d X_WC = CameraPose(RobotOf(scene), scene.start_joints);
    const Eigen::Vector3d to_roi = scene.roi_center_W - X_WC.translation();
    EXPECT_GE(to_roi.norm(), options.start.distance_min - 1e-6) << "seed " << seed;
    EXPECT_LE(to_roi.norm(), options.start.distance_max + 1e-6) << "seed " << seed;
    EXPECT_GT(X_WC.linear().col(2).dot(to_roi.normalized()), 1.0 - 1e-9) << "seed " << seed;
    // From there the OOI shows at most visible_max of itself, and is in view.
    RaycastCamera camera(scene.geometry, scene.camera), alone(OoiPart(scene.geometry), scene.camera);
    const int seen = cv::countNonZero(camera.Render(X_WC).ooi_mask);
    const int all = cv::countNonZero(alone.Render(X_WC).ooi_mask);
    EXPECT_GT(all, 0) << "seed " << seed;
    EXPECT_LE(seen, options.start.visible_max * all) << "seed " << seed;
    // The arm touches neither the plant (a leaf included) nor itself. (Seed
    // 1's first draw of either species has the tool 6.5 cm into the forearm.)
    const Ur5eModel robot = RobotOf(scene);
    const std::vector<RobotBody> bodies = Ur5eBodies(robot, scene.bodies);
    const ContactStep contact =
        ContactAt(SceneCollision(scene.geometry), robot, bodies, SelfCollisionPairs(robot, bodies), scene.start_joints);
    EXPECT_FALSE(contact.Collision()) << "seed " << seed << ": self " << contact.SelfClearance();
    EXPECT_GT(contact.Clearance(ObjectClass::kLeaf), 0.0) << "seed " << seed;
    // The same seed: the same scene.
    const SceneDescription again = PlantScene(Base(), options, seed);
    EXPECT_EQ(again.start_joints, scene.start_joints);
    EXPECT_EQ(again.geometry.meshes[0]->vertices_W[7], scene.geometry.meshes[0]->vertices_W[7]);
  }
}

TEST(PlantScenesRange, AStartNoPoseMeetsIsRefusedByName) {
  PlantSceneOptions options;
  options.start.distance_min = 1.9;  // beyond the UR5e's reach from its base
  options.start.distance_max = 2.0;
  options.start.tries = 5;
  const std::string message = ErrorMessageOf([&] { PlantScene(Base(), options, 1); });
  EXPECT_NE(message.find(UNVEIL_DATA_DIR "/scenes/vine.yaml (capsicum_1): no start pose of 5 drawn (seed 1, "
                                         "distance [1.9, 2] m, within 30 deg)"),
            std::string::npos)
      << message;
}

INSTANTIATE_TEST_SUITE_P(Species, PlantScenes, ::testing::Values(PlantSpecies::kCapsicum, PlantSpecies::kVine),
                         [](const auto& info) { return std::string(PlantSpeciesName(info.param)); });

}  // namespace
}  // namespace unveil
