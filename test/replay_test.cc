#include "lib/replay/replay.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <unistd.h>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "lib/common/check.h"
#include "lib/perception/cloud_io.h"

namespace unveil {
namespace {
namespace fs = std::filesystem;

const std::string kFrames = UNVEIL_DATA_DIR "/samples/frames";
const std::string kPcd = UNVEIL_DATA_DIR "/samples/pcd";

ReplayConfig SampleConfig(const std::string& input) {
  ReplayConfig config;
  config.input = input;
  config.roi_center_C = Eigen::Vector3d(0.0, 0.01, 0.45);
  return config;
}

std::vector<ReplayRow> Replay(const ReplayConfig& config, std::string* csv_text = nullptr) {
  std::ostringstream csv;
  std::vector<ReplayRow> rows;
  RunReplay(config, &csv, {}, [&](const ReplayRow& row) { rows.push_back(row); });
  if (csv_text != nullptr) *csv_text = csv.str();
  return rows;
}

// The replay's numbers are those of the stage and the servo task called
// directly, frame by frame, with the same loop (setPoints, then one frame
// period of control cycles).
TEST(Replay, AgreesWithTheTaskCalledDirectly) {
  const ReplayConfig config = SampleConfig(kFrames);
  std::string csv;
  const std::vector<ReplayRow> rows = Replay(config, &csv);
  ASSERT_EQ(rows.size(), 3u);

  UnveilTask task(config.task);
  const int cycles = static_cast<int>(std::lround(1.0 / (15.0 * config.task.control_period)));
  ASSERT_EQ(cycles, 33);
  for (int i = 0; i < 3; ++i) {
    const std::string stem = kFrames + "/vine_00" + std::to_string(i);
    const RgbdFrame frame =
        LoadRgbdFrame({stem + "_color.png", stem + "_depth.png", stem + "_intrinsics.yaml"});
    const cv::Mat mask = SegmentRed(frame.bgr, RedSegmentationParams());
    const auto cloud = RgbdToCloud(frame.bgr, frame.depth, mask, frame.intrinsics, config.cloud);
    const ClassifiedPoints points = SplitByLabel(*cloud);
    task.setPoints(points.ooi_C, points.obstacle_C);
    for (int c = 0; c < cycles; ++c) {
      task.setRoiCenter(config.roi_center_C);
      task.computeControlLaw();
    }
    EXPECT_EQ(rows[i].n_ooi, points.ooi_C.cols());
    EXPECT_EQ(rows[i].n_obstacle, points.obstacle_C.cols());
    EXPECT_EQ(rows[i].twist, task.twist()) << "frame " << i;
    EXPECT_EQ(rows[i].v_c2, task.v_c2()) << "frame " << i;
    EXPECT_EQ(rows[i].file, "vine_00" + std::to_string(i));
  }
  // The leaf moves aside over the three frames: more of the tube is seen.
  EXPECT_LT(rows[0].n_ooi, rows[1].n_ooi);
  EXPECT_LT(rows[1].n_ooi, rows[2].n_ooi);
  EXPECT_GT(rows[0].active_pairs, 0);
  // The CSV: a header and three complete rows.
  std::istringstream lines(csv);
  std::string line;
  int count = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 25) << line;
    ++count;
  }
  EXPECT_EQ(count, 4);
}

// The shipped PCD files are the same frames' clouds: the binary ones replay
// to the same twists bit for bit, the ASCII one to within its decimals.
TEST(Replay, PcdFilesReplayLikeTheirFrames) {
  const auto from_frames = Replay(SampleConfig(kFrames));
  const auto from_pcd = Replay(SampleConfig(kPcd));
  ASSERT_EQ(from_pcd.size(), 3u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(from_pcd[i].twist, from_frames[i].twist) << i;
  }
  EXPECT_EQ(from_pcd[2].n_ooi, from_frames[2].n_ooi);
  EXPECT_TRUE(from_pcd[2].twist.isApprox(from_frames[2].twist, 1e-4));
}

class ReplayBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("unveil_replay_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy_file(kPcd + "/vine_000.pcd", dir_ / "a.pcd");
    fs::copy_file(kPcd + "/vine_001.pcd", dir_ / "b.pcd");
    fs::copy_file(kPcd + "/vine_000.pcd", dir_ / "c.pcd");
    fs::resize_file(dir_ / "b.pcd", fs::file_size(dir_ / "b.pcd") / 2);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// By default a bad frame stops the replay with its one-line error, after
// the complete rows of the frames before it.
TEST_F(ReplayBadInput, StopsAtTheBadFrame) {
  std::ostringstream csv;
  try {
    RunReplay(SampleConfig(dir_.string()), &csv);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir_ / "b.pcd").string() + ": truncated or corrupt data (the header declares 9216 points)");
  }
  const std::string text = csv.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2);  // header + frame a
  EXPECT_EQ(text.back(), '\n');
}

// With skip_bad it goes on, reports and counts the bad frame.
TEST_F(ReplayBadInput, SkipBadGoesOn) {
  ReplayConfig config = SampleConfig(dir_.string());
  config.skip_bad = true;
  std::ostringstream csv;
  std::vector<std::string> errors;
  const ReplaySummary summary =
      RunReplay(config, &csv, [&](const std::string& e) { errors.push_back(e); });
  EXPECT_EQ(summary.frames, 2);
  EXPECT_EQ(summary.skipped, 1);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("b.pcd: truncated"), std::string::npos);
  const std::string text = csv.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
}

}  // namespace
}  // namespace unveil
