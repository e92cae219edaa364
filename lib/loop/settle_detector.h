#pragma once
/// @file
/// When a servo run's motion has settled: the commanded twist's norm below a
/// threshold for a number of consecutive control steps. The loop stops
/// there; the servo node reports "settled" while it lasts.

namespace unveil {

class SettleDetector {
 public:
  /// `hold_steps` consecutive quiet steps (at least 1) make a settled motion.
  SettleDetector(double threshold, long long hold_steps);
  /// The hold for `hold` seconds at `control_period`: llround(hold / period).
  static SettleDetector ForDuration(double threshold, double hold, double control_period);
  /// Feeds step `step`'s twist norm (an input that commands nothing for a
  /// reason is fed as +inf by the caller); true while the current quiet
  /// stretch has lasted hold_steps.
  bool Update(long long step, double twist_norm);
  /// First step of the current quiet stretch, or -1.
  long long quiet_since() const { return quiet_since_; }
  bool settled() const { return settled_; }

 private:
  double threshold_;
  long long hold_steps_;
  long long quiet_since_{-1};
  bool settled_{false};
};

}  // namespace unveil
