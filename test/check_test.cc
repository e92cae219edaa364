#include "lib/common/check.h"

#include <gtest/gtest.h>

namespace unveil {
namespace {

// The one line names the field and its value, then the check that failed.
TEST(Check, PrintsTheMessageAndTheFailedCondition) {
  const double radius = -1.0;
  try {
    UNVEIL_THROW_UNLESS(radius > 0.0, "radius must be > 0, got " << radius);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "radius must be > 0, got -1");
    EXPECT_EQ(e.check(), "radius > 0.0");
    EXPECT_STREQ(e.what(), "radius must be > 0, got -1 [check failed: radius > 0.0]");
  }
  // A stated refusal has no condition to print.
  try {
    UNVEIL_THROW_UNLESS(false, "x.pcd: not a PCD file");
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "x.pcd: not a PCD file");
  }
  EXPECT_NO_THROW(UNVEIL_THROW_UNLESS(radius < 0.0, "never"));
}

// Fuzzing found refusals that quoted a newline of the file (a YAML error's
// text, a value that is not a number): what() is always one line.
TEST(Check, FuzzFindingNewlineInAMessageIsEscaped) {
  const InputError e("a.yaml:3: k: expected a number, got '96\n\r\t\x01'", "ok\n");
  EXPECT_EQ(e.message(), "a.yaml:3: k: expected a number, got '96\\n\\r\\t\\x01'");
  EXPECT_STREQ(e.what(), "a.yaml:3: k: expected a number, got '96\\n\\r\\t\\x01' [check failed: ok\\n]");
}

}  // namespace
}  // namespace unveil
