#include "lib/replay/replay.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <unistd.h>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "lib/common/check.h"
#include "lib/perception/pcd_file.h"
#include "lib/perception/rgbd_frame_file.h"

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

std::vector<StepRecord> Replay(const ReplayConfig& config, std::string* csv_text = nullptr) {
  std::ostringstream csv;
  std::vector<StepRecord> rows;
  RunReplay(config, &csv, {}, [&](const StepRecord& row) { rows.push_back(row); });
  if (csv_text != nullptr) *csv_text = csv.str();
  return rows;
}

// The replay's numbers are those of the stage and the servo task called
// directly, frame by frame, with the same loop (setPoints, then one frame
// period of control cycles).
TEST(Replay, AgreesWithTheTaskCalledDirectly) {
  const ReplayConfig config = SampleConfig(kFrames);
  std::string csv;
  const std::vector<StepRecord> rows = Replay(config, &csv);
  ASSERT_EQ(rows.size(), 3u);

  // The CSV rows, column by column (written exactly: the shortest text that reads back).
  std::vector<std::vector<std::string>> table;
  {
    std::istringstream lines(csv);
    std::string line;
    while (std::getline(lines, line)) {
      std::vector<std::string> cells;
      std::istringstream cols(line);
      std::string cell;
      while (std::getline(cols, cell, ',')) cells.push_back(cell);
      table.push_back(cells);
    }
  }
  ASSERT_EQ(table.size(), 4u);
  ASSERT_EQ(table[0].size(), 26u);
  EXPECT_EQ(table[0][0], "frame");
  EXPECT_EQ(table[0][25], "status");

  UnveilTask task(config.task);
  const int cycles = static_cast<int>(std::lround(1.0 / (15.0 * config.task.control_period)));
  ASSERT_EQ(cycles, 33);
  for (int i = 0; i < 3; ++i) {
    const std::string stem = kFrames + "/vine_00" + std::to_string(i);
    const RgbdFrame frame =
        LoadRgbdFrame({stem + "_color.png", stem + "_depth.png", stem + "_intrinsics.yaml"});
    const cv::Mat mask = Segment(frame.bgr, SegmentationParams());
    const auto cloud = RgbdToCloud(frame.bgr, frame.depth, mask, frame.intrinsics, config.cloud);
    const ClassifiedPoints points = SplitByLabel(*cloud);
    task.setPoints(points.ooi_C, points.obstacle_C);
    for (int c = 0; c < cycles; ++c) {
      task.setRoiCenter(config.roi_center_C);
      task.computeControlLaw();
    }
    EXPECT_EQ(rows[i].diagnostics.n, points.ooi_C.cols());
    EXPECT_EQ(rows[i].diagnostics.m, points.obstacle_C.cols());
    EXPECT_EQ(rows[i].twist, task.twist()) << "frame " << i;
    EXPECT_EQ(rows[i].v_c2, task.v_c2()) << "frame " << i;
    EXPECT_EQ(rows[i].file, "vine_00" + std::to_string(i));
    // Every column of the CSV row against the task called directly.
    const std::vector<std::string>& r = table[static_cast<std::size_t>(i) + 1];
    ASSERT_EQ(r.size(), 26u);
    EXPECT_EQ(r[0], std::to_string(i));
    EXPECT_EQ(r[1], "vine_00" + std::to_string(i));
    EXPECT_EQ(std::stoi(r[2]), task.diagnostics().n);
    EXPECT_EQ(std::stoi(r[3]), task.diagnostics().m);
    EXPECT_EQ(std::stoi(r[4]), task.diagnostics().active_pairs);
    EXPECT_EQ(std::stod(r[5]), task.diagnostics().min_r_hat);
    EXPECT_EQ(std::stod(r[6]), task.diagnostics().theta);
    for (int k = 0; k < 6; ++k) {
      EXPECT_EQ(std::stod(r[7 + k]), task.twist()[k]) << "frame " << i << " twist " << k;
      EXPECT_EQ(std::stod(r[13 + k]), task.v_c1()[k]) << "frame " << i << " v_c1 " << k;
      EXPECT_EQ(std::stod(r[19 + k]), task.v_c2()[k]) << "frame " << i << " v_c2 " << k;
    }
    EXPECT_EQ(r[25], ToString(task.status()));
  }
  // The leaf moves aside over the three frames: more of the tube is seen.
  EXPECT_LT(rows[0].diagnostics.n, rows[1].diagnostics.n);
  EXPECT_LT(rows[1].diagnostics.n, rows[2].diagnostics.n);
  EXPECT_GT(rows[0].diagnostics.active_pairs, 0);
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
  EXPECT_EQ(from_pcd[2].diagnostics.n, from_frames[2].diagnostics.n);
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
    EXPECT_EQ(e.message(),
              (dir_ / "b.pcd").string() + ": truncated or corrupt data (the header declares 9216 points)");
  }
  const std::string text = csv.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2);  // header + frame a
  EXPECT_EQ(text.back(), '\n');
}

// An output that cannot be written stops the replay even with skip_bad (it
// is not a bad frame).
TEST_F(ReplayBadInput, WriteFailureIsNotABadFrame) {
  fs::remove(dir_ / "b.pcd");
  ReplayConfig config = SampleConfig(dir_.string());
  config.skip_bad = true;
  config.write_clouds_dir = (dir_ / "out").string();
  fs::create_directories(dir_ / "out" / "c.pcd");  // a folder where c.pcd should go
  std::ostringstream csv;
  EXPECT_THROW(RunReplay(config, &csv), InputError);
  config.write_clouds_dir = (dir_ / "a.pcd").string();  // a file, not a folder
  try {
    config.Validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "--write-clouds: '" + (dir_ / "a.pcd").string() +
                                         "' exists and is not a folder");
  }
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
  EXPECT_NE(csv.str().find("\n2,c,"), std::string::npos);  // frame keeps its input position
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("b.pcd: truncated"), std::string::npos);
  const std::string text = csv.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
}

}  // namespace
}  // namespace unveil
