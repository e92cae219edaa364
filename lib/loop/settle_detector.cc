#include "lib/loop/settle_detector.h"

#include <algorithm>
#include <cmath>

#include "lib/common/ticks.h"

namespace unveil {

SettleDetector::SettleDetector(double threshold, long long hold_steps)
    : threshold_(threshold), hold_steps_(std::max(1LL, hold_steps)) {}

SettleDetector SettleDetector::ForDuration(double threshold, double hold, double control_period) {
  return SettleDetector(threshold, NearestPeriods(hold, control_period));
}

bool SettleDetector::Update(long long step, double twist_norm) {
  if (twist_norm < threshold_) {
    if (quiet_since_ < 0) quiet_since_ = step;
  } else {
    quiet_since_ = -1;
  }
  settled_ = quiet_since_ >= 0 && step - quiet_since_ + 1 >= hold_steps_;
  return settled_;
}

}  // namespace unveil
