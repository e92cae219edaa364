#include "sim/vine_study.h"

#include <gtest/gtest.h>

namespace unveil {
namespace {

const std::string kVine = UNVEIL_DATA_DIR "/scenes/vine.yaml";

// Only the leaves move, within the jitter, the same way for the same seed.
TEST(VineStudy, JitterMovesOnlyTheLeaves) {
  const SceneDescription base = LoadSceneFile(kVine);
  const SceneDescription a = JitterLeaves(base, 5, 0.02, 20.0), b = JitterLeaves(base, 5, 0.02, 20.0);
  const SceneDescription c = JitterLeaves(base, 6, 0.02, 20.0);
  int leaves = 0;
  for (std::size_t i = 0; i < base.primitives.size(); ++i) {
    const Primitive& p0 = base.primitives[i];
    const Primitive& pa = a.primitives[i];
    EXPECT_TRUE(pa.X_WP.isApprox(b.primitives[i].X_WP));
    if (p0.shape != PrimitiveShape::kDisc) {
      EXPECT_TRUE(pa.X_WP.isApprox(p0.X_WP)) << p0.name;
      continue;
    }
    ++leaves;
    const Eigen::Vector3d shift = pa.X_WP.translation() - p0.X_WP.translation();
    EXPECT_LE(shift.cwiseAbs().maxCoeff(), 0.02);
    EXPECT_GT(shift.norm(), 0.0);
    // A turn about the vertical only: the leaf's normal keeps its height.
    EXPECT_NEAR((pa.X_WP.linear().col(2)).z(), (p0.X_WP.linear().col(2)).z(), 1e-12);
    EXPECT_FALSE(pa.X_WP.isApprox(c.primitives[i].X_WP));
  }
  EXPECT_EQ(leaves, 3);
}

// One run: the visible fractions are the seen over the unoccluded OOI
// pixels, and success follows the 95 % rule.
TEST(VineStudy, OneRun) {
  VineStudyConfig config;
  config.scene_path = kVine;
  const SceneResult r = RunVineScene(config, LoadSceneFile(kVine), 2);
  std::printf("seed 2: visible %.3f -> %.3f, %s\n", r.initial_visible, r.final_visible, r.success ? "success" : "failure");
  EXPECT_GE(r.initial_visible, 0.0);
  EXPECT_LE(r.final_visible, 1.0);
  EXPECT_EQ(r.success, r.final_visible >= 0.95);
  EXPECT_GT(r.final_visible, r.initial_visible);
}

}  // namespace
}  // namespace unveil
