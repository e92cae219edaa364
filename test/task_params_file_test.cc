#include "lib/controller/task_params_file.h"

#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "test/error_message.h"

#include "test/temp_path.h"

#include "lib/common/check.h"

namespace unveil {
namespace {

void ExpectSame(const UnveilTaskParams& a, const UnveilTaskParams& b) {
  EXPECT_EQ(a.occlusion.d_c, b.occlusion.d_c);
  EXPECT_EQ(a.occlusion.d_0, b.occlusion.d_0);
  EXPECT_EQ(a.occlusion.k, b.occlusion.k);
  EXPECT_EQ(a.occlusion.r_hat_floor_ratio, b.occlusion.r_hat_floor_ratio);
  EXPECT_EQ(a.occlusion.pivot_lever_ratio, b.occlusion.pivot_lever_ratio);
  EXPECT_EQ(a.reaching.k_p, b.reaching.k_p);
  EXPECT_EQ(a.reaching.k_o, b.reaching.k_o);
  EXPECT_EQ(a.reaching.roi_radius, b.reaching.roi_radius);
  EXPECT_EQ(a.max_linear_speed, b.max_linear_speed);
  EXPECT_EQ(a.max_angular_speed, b.max_angular_speed);
  EXPECT_EQ(a.filter_pole, b.filter_pole);
  EXPECT_EQ(a.control_period, b.control_period);
  EXPECT_EQ(a.input_timeout, b.input_timeout);
  EXPECT_EQ(a.occlusion.reference, b.occlusion.reference);
  EXPECT_EQ(a.occlusion.threads, b.occlusion.threads);
}

class TaskParamsFile : public ::testing::Test {
 protected:
  std::string Write(const std::string& text) {
    std::ofstream(path_) << text;
    return path_;
  }
  std::string ErrorOf(const std::string& text) {
    return ErrorMessageOf([&] { LoadTaskParams(Write(text), UnveilTaskParams::PaperSimulation()); });
  }
  void TearDown() override { std::remove(path_.c_str()); }
  std::string path_ = TempPath("unveil_params_test", ".yaml");
};

// The shipped files are the presets, field for field.
TEST_F(TaskParamsFile, ShippedFilesMatchThePresets) {
  const UnveilTaskParams base;  // defaults differ from both presets somewhere
  ExpectSame(LoadTaskParams(UNVEIL_DATA_DIR "/params/paper_simulation.yaml", base),
             UnveilTaskParams::PaperSimulation());
  ExpectSame(LoadTaskParams(UNVEIL_DATA_DIR "/params/paper_experiment.yaml", base),
             UnveilTaskParams::PaperExperiment());
}

TEST_F(TaskParamsFile, RoundTripKeepsEveryField) {
  UnveilTaskParams p = UnveilTaskParams::PaperExperiment();
  p.filter_pole = -std::numeric_limits<double>::infinity();
  p.occlusion.d_c = 0.0123456789012345;
  p.occlusion.reference = true;
  p.occlusion.threads = 1;
  SaveTaskParams(path_, p);
  ExpectSame(LoadTaskParams(path_, UnveilTaskParams::PaperSimulation()), p);
}

TEST_F(TaskParamsFile, AFieldGivenTwiceIsRefused) {
  EXPECT_EQ(ErrorOf("k: 0.07\nd_0: 0.3\nk: 0.08\n"), path_ + ":3: 'k' is given twice (first on line 1)");
}

TEST_F(TaskParamsFile, AbsentFieldsKeepTheBase) {
  const UnveilTaskParams p = LoadTaskParams(Write("k: 0.07\n"), UnveilTaskParams::PaperSimulation());
  EXPECT_EQ(p.occlusion.k, 0.07);
  EXPECT_EQ(p.reaching.k_o, 200.0);
}

// Fuzzing (fuzz_intrinsics_yaml, on the flat parameter files all of these
// share) found a key that is a map, whose yaml-cpp exception ended the
// program, and values whose newline went into the error: one line now.
TEST_F(TaskParamsFile, FuzzFindingKeyThatIsAMapAndANewlineInAValue) {
  EXPECT_EQ(ErrorOf("k: 0.07\n? {f: 1}\n: 2\n"), path_ + ":2: a field name must be a plain word");
  EXPECT_EQ(ErrorOf("k: \"0.1\\n2\"\n"), path_ + ":1: k: expected a number, got '0.1\\n2'");
}

TEST_F(TaskParamsFile, BadInputNamesFileLineFieldAndValue) {
  EXPECT_EQ(ErrorOf("d_c: 0.1\nd_0: -0.3\n"),
            path_ + ":2: d_0 must be a finite number > 0, got -0.3");
  EXPECT_EQ(ErrorOf("d_c: 0.1\n\nd0: 0.3\n"), path_ + ":3: unknown field 'd0'");
  EXPECT_EQ(ErrorOf("k: fast\n"), path_ + ":1: k: expected a number, got 'fast'");
  EXPECT_EQ(ErrorOf("k: [1, 2]\n"), path_ + ":1: k: expected a number");
  EXPECT_EQ(ErrorOf("vc2_reference: 2\n"), path_ + ":1: vc2_reference: expected true or false, got '2'");
  EXPECT_EQ(ErrorOf("vc2_threads: 0\n"), path_ + ":1: vc2_threads must be in [1, 64], got 0");
  EXPECT_EQ(ErrorOf("filter_pole: 3\n"),
            path_ + ":1: filter_pole must be < 0 (or -inf for no filter), got 3");
  EXPECT_EQ(ErrorOf("- 1\n- 2\n"), path_ + ": expected a map of parameter fields");
  EXPECT_EQ(ErrorOf("k: [1, 2\n").rfind(path_ + ":", 0), 0u);  // not YAML
  try {
    LoadTaskParams("/nonexistent/params.yaml", UnveilTaskParams());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "/nonexistent/params.yaml: cannot open the parameter file");
  }
}

}  // namespace
}  // namespace unveil
