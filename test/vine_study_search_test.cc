// The vine study's search, on the seed whose stalk is hidden at the start.
// Label "heavy" (test/CMakeLists.txt): four whole runs, left out of the
// sanitizer suite, where vine_study_test runs the same study code.
#include "sim/study/vine_study.h"

#include <gtest/gtest.h>
#include <cstdio>

namespace unveil {
namespace {

const std::string kVine = UNVEIL_DATA_DIR "/scenes/vine.yaml";

// A scene whose stalk is wholly hidden at the start (seed 6 of the vine
// protocol): the paper's controller never sees it (v_c2 = 0 with n = 0), and
// neither does reach; unveil+'s search finds it and unveils it, and so does
// mts, whose views 3 cm aside see past the leaves.
TEST(VineStudy, TheSearchFindsAStalkHiddenAtTheStart) {
  VineStudyConfig config;
  config.scene_path = kVine;
  const SceneDescription base = LoadSceneFile(kVine);
  auto run = [&](const std::string& kind) {
    VineStudyConfig c = config;
    c.loop.task.controller = kind;
    return RunVineScene(c, base, 6);
  };
  const SceneResult paper = run("paper"), plus = run("unveil+");
  std::printf("seed 6: paper %.3f -> %.3f, unveil+ %.3f -> %.3f\n", paper.initial_visible, paper.final_visible,
              plus.initial_visible, plus.final_visible);
  EXPECT_EQ(paper.initial_visible, 0.0);
  EXPECT_EQ(paper.final_visible, 0.0);
  EXPECT_EQ(plus.initial_visible, 0.0);
  EXPECT_TRUE(plus.success);
  EXPECT_EQ(run("reach").final_visible, 0.0);
  const SceneResult mts = run("mts");
  std::printf("seed 6: mts %.3f -> %.3f\n", mts.initial_visible, mts.final_visible);
  EXPECT_TRUE(mts.success);
  // The time to unveil: when the 95 % rule first held (a frame's view).
  ASSERT_TRUE(plus.time_to_unveil.has_value());
  EXPECT_GT(*plus.time_to_unveil, 0.0);
  EXPECT_LE(*plus.time_to_unveil, plus.duration);
  EXPECT_FALSE(paper.time_to_unveil.has_value());
}

}  // namespace
}  // namespace unveil
