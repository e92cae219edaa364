// The study program's logic in the library: the protocols and their
// defaults (what --help prints), flag checks, and the --compare grid.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lib/common/check.h"
#include "sim/study/study_config.h"
#include "sim/study/study_request.h"
#include "sim/study/vine_study.h"
#include "test/temp_path.h"

namespace unveil {
namespace {

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(StudyRequest, ProtocolsCarryTheDefaultsTheStudiesUse) {
  std::vector<std::string> names;
  for (const StudyProtocol& p : StudyProtocols()) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"paper", "calibrated", "vine", "vine-dense", "vine-noisy", "plant-capsicum",
                                            "plant-vine", "scene"}));
  const VineStudyConfig vine;
  for (const StudyProtocol& p : StudyProtocols()) {
    if (p.renders_scene) {
      EXPECT_EQ(p.scenes, vine.scenes) << p.name;
      EXPECT_EQ(p.t_max, vine.loop.t_max) << p.name;
      EXPECT_EQ(p.settle_threshold, vine.loop.settle_threshold) << p.name;
      EXPECT_EQ(p.settle_hold, vine.loop.settle_hold) << p.name;
    } else {
      const StudyConfig paper = StudyConfig::ForProtocol(p.name);
      EXPECT_EQ(p.scenes, paper.scenes) << p.name;
      EXPECT_EQ(p.t_max, paper.t_max) << p.name;
      EXPECT_EQ(p.settle_threshold, paper.settle_threshold) << p.name;
      EXPECT_EQ(p.settle_hold, paper.settle_hold) << p.name;
    }
  }
  EXPECT_EQ(FindStudyProtocol("literal"), nullptr);
  EXPECT_NE(PerProtocol(&StudyProtocol::scenes).find("vine " + std::to_string(vine.scenes)), std::string::npos);
}

TEST(StudyRequest, BadFlagsAreRefusedNamingThem) {
  StudyRequest request;
  request.out = TempPath("study_request_bad");
  request.protocol = "literal";
  EXPECT_THROW(RunStudyRequest(request), InputError);
  request.protocol = "vine";
  request.fov = "70x43";  // the paper protocols' flag
  try {
    RunStudyRequest(request);
    ADD_FAILURE() << "--fov accepted by --protocol vine";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--fov is not used by --protocol vine"), std::string::npos) << e.what();
  }
  request = StudyRequest();
  request.out = TempPath("study_request_bad");
  request.compare = true;
  request.protocols = "paper,vine-noisier";
  EXPECT_THROW(RunComparisonRequest(request), InputError);
  EXPECT_FALSE(std::filesystem::exists(request.out + "/paper_reach"));  // refused before any study ran
}

// The grid: every controller on every protocol, but a controller that scores
// views is skipped where no scene is rendered; one row per study run.
TEST(StudyRequest, TheComparisonGridSkipsWhatCannotRun) {
  StudyRequest request;
  request.out = TempPath("study_request_grid");
  request.scene = UNVEIL_DATA_DIR "/scenes/vine.yaml";
  request.compare = true;
  request.quiet = true;
  request.scenes = 1;
  request.t_max = 0.2;
  request.controllers = "reach,nbv-oracle";
  request.protocols = "paper,vine";
  RunComparisonRequest(request);
  const std::vector<std::string> rows = Lines(request.out + "/comparison.csv");
  ASSERT_EQ(rows.size(), 4u) << "header + paper/reach, vine/reach, vine/nbv-oracle";
  EXPECT_EQ(rows[1].rfind("paper,reach,", 0), 0u) << rows[1];
  EXPECT_EQ(rows[2].rfind("vine,reach,", 0), 0u) << rows[2];
  EXPECT_EQ(rows[3].rfind("vine,nbv-oracle,", 0), 0u) << rows[3];
  EXPECT_FALSE(std::filesystem::exists(request.out + "/paper_nbv-oracle"));
  std::filesystem::remove_all(request.out);
}

}  // namespace
}  // namespace unveil
