#include "lib/loop/settle_detector.h"

#include <gtest/gtest.h>

namespace unveil {
namespace {

// Settling: the quiet stretch must last hold_steps steps in a row; a loud
// step restarts it; the duration is where the final stretch began.
TEST(SettleDetector, QuietStretchOfHoldSteps) {
  SettleDetector settle(1e-2, 3);
  const double norms[] = {1.0, 0.005, 0.005, 0.5, 0.001, 0.002, 0.003, 0.0};
  bool settled_at[8];
  for (int step = 0; step < 8; ++step) settled_at[step] = settle.Update(step, norms[step]);
  for (int step = 0; step < 6; ++step) EXPECT_FALSE(settled_at[step]) << step;
  EXPECT_TRUE(settled_at[6]);
  EXPECT_TRUE(settled_at[7]);  // still quiet
  EXPECT_EQ(settle.quiet_since(), 4);
  // Motion again (the servo's status leaves "settled"): not settled until a new stretch.
  EXPECT_FALSE(settle.Update(8, 0.5));
  EXPECT_FALSE(settle.settled());
  EXPECT_EQ(settle.quiet_since(), -1);
  SettleDetector immediate(1e-2, 0);  // a zero hold still needs one quiet step
  EXPECT_FALSE(immediate.Update(0, 0.5));
  EXPECT_TRUE(immediate.Update(1, 0.0));
  EXPECT_EQ(immediate.quiet_since(), 1);
}

TEST(SettleDetector, HoldFromSeconds) {
  // 1 s at 2 ms: 500 quiet steps.
  SettleDetector settle = SettleDetector::ForDuration(1e-2, 1.0, 0.002);
  for (int step = 0; step < 499; ++step) EXPECT_FALSE(settle.Update(step, 0.0)) << step;
  EXPECT_TRUE(settle.Update(499, 0.0));
}

}  // namespace
}  // namespace unveil
