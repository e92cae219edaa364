#include "lib/loop/roi_file.h"

#include <fstream>

#include <gtest/gtest.h>

#include "test/error_message.h"

#include "lib/common/check.h"
#include "test/temp_path.h"

namespace unveil {
namespace {

class RoiFile : public ::testing::Test {
 protected:
  std::string Write(const std::string& text) {
    std::ofstream(path_) << text;
    return path_;
  }
  std::string ErrorOf(const std::string& text) {
    return ErrorMessageOf([&] { LoadRoiFile(Write(text)); });
  }
  void TearDown() override { std::remove(path_.c_str()); }
  std::string path_ = TempPath("unveil_roi", ".yaml");
};

// The ROI of a scene file, read without the simulator; a file holding only
// the roi map is enough; the other keys are not this reader's.
TEST_F(RoiFile, ReadsTheRoiOfAnyFile) {
  const RoiDescription vine = LoadRoiFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
  EXPECT_GT(vine.radius, 0.0);
  const RoiDescription own = LoadRoiFile(Write("roi: {center: [0.1, -0.2, 1.5], radius: 0.25}\n"));
  EXPECT_EQ(own.center_W, Eigen::Vector3d(0.1, -0.2, 1.5));
  EXPECT_EQ(own.radius, 0.25);
  EXPECT_NO_THROW(LoadRoiFile(Write("roi: {center: [0, 0, 1], radius: 0.5}\nrobot: {}\n")));
}

TEST_F(RoiFile, ErrorsNameFileLineAndField) {
  EXPECT_EQ(ErrorOf("roi: {center: [0, 0, 1], radius: -1}\n"), path_ + ":1: roi: radius must be > 0, got -1");
  EXPECT_EQ(ErrorOf("roi: {radius: 0.5}\n"), path_ + ":1: roi: missing field 'center'");
  EXPECT_EQ(ErrorOf("other: 1\n"), path_ + ":1: scene: missing field 'roi'");
  EXPECT_EQ(ErrorOf("roi: {center: [0, 0], radius: 0.5}\n").substr(0, path_.size() + 3), path_ + ":1:");
  EXPECT_EQ(ErrorOf("- 1\n"), path_ + ": expected a map with an 'roi' field");
  try {
    LoadRoiFile("/nonexistent/roi.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "/nonexistent/roi.yaml: cannot open the file");
  }
}

}  // namespace
}  // namespace unveil
