#include "lib/loop/servo_loop.h"

#include <chrono>
#include <cmath>

#include "lib/common/check.h"
#include "lib/loop/settle_detector.h"

namespace unveil {

void ServoLoopConfig::Validate() const {
  UNVEIL_THROW_UNLESS(std::isfinite(control_period) && control_period > 0.0 && control_period <= 0.1,
                      "the control period must be in (0, 0.1] s, got " << control_period);
  UNVEIL_THROW_UNLESS(camera_rate > 0.0, "--camera-rate must be > 0, got " << camera_rate);
  UNVEIL_THROW_UNLESS(t_max > 0.0 && (std::isinf(t_max) || t_max <= 3600.0),
                      "--t-max must be in (0, 3600] s, got " << t_max);
  UNVEIL_THROW_UNLESS(std::isfinite(settle_threshold) && settle_threshold > 0.0,
                      "--settle-threshold must be > 0, got " << settle_threshold);
  UNVEIL_THROW_UNLESS(std::isfinite(settle_hold) && settle_hold >= 0.0,
                      "--settle-hold must be >= 0 s, got " << settle_hold);
  UNVEIL_THROW_UNLESS(roi_center_W.allFinite(), "the ROI centre must be finite, got " << roi_center_W.transpose());
}

bool IsFrameStep(long long step, double camera_rate, double control_rate) {
  if (!(camera_rate < control_rate)) return true;
  auto frame_of = [&](long long s) {
    return static_cast<long long>(std::floor(s * camera_rate / control_rate + 1e-9));
  };
  return step == 0 || frame_of(step) != frame_of(step - 1);
}

ServoLoopResult RunServoLoop(const ServoLoopConfig& config, Robot* robot, Sensor* sensor,
                             ServoController* controller,
                             const std::function<void(const StepRecord&)>& on_step) {
  config.Validate();
  const auto wall_start = std::chrono::steady_clock::now();
  const double dt = config.control_period;
  const double control_rate = 1.0 / dt;
  const long long max_steps = std::isinf(config.t_max)
                                  ? std::numeric_limits<long long>::max()
                                  : static_cast<long long>(std::floor(config.t_max / dt + 1e-9));
  SettleDetector settle = SettleDetector::ForDuration(config.settle_threshold, config.settle_hold, dt);

  ServoLoopResult result;
  StepRecord record;
  long long step = 0;
  for (;; ++step) {
    record.step = step;
    record.t = step * dt;
    record.X_WC = robot->X_WC();
    record.new_frame = IsFrameStep(step, config.camera_rate, control_rate);
    record.frame_period_ends = IsFrameStep(step + 1, config.camera_rate, control_rate);
    if (record.new_frame) {
      std::optional<ClassifiedCloud> cloud = sensor->Observe(record.X_WC, record.t);
      if (!cloud) {
        result.input_ended = true;
        break;
      }
      controller->setPointsAt(cloud->X_WC, cloud->ooi_C, cloud->obstacle_C);
      ++result.frames;
    }
    if (step == max_steps && !config.command_at_t_max) break;
    const Eigen::Vector3d p_r_C = record.X_WC.inverse() * config.roi_center_W;
    controller->setRoiCenter(p_r_C);
    controller->setCameraPose(record.X_WC);
    controller->computeControlLaw();
    robot->SetVelocity(controller->twist());

    record.dist_roi = p_r_C.norm();
    RecordController(*controller, &record);
    robot->Record(&record);
    sensor->Record(&record);
    result.metrics.Add(record);
    if (on_step) on_step(record);

    // A step that commands zero for a reason (stale or invalid input) is
    // not a settled motion.
    const double quiet_norm = controller->diagnostics().status == TaskStatus::kOk
                                  ? controller->twist().norm()
                                  : std::numeric_limits<double>::infinity();
    if (step == max_steps || (config.stop_when_settled && settle.Update(step, quiet_norm))) break;
    robot->Advance(dt);
  }
  result.steps = step;
  result.settled = settle.settled();
  result.duration = result.settled ? settle.quiet_since() * dt
                                   : (result.input_ended || std::isinf(config.t_max) ? step * dt : config.t_max);
  result.X_WC = robot->X_WC();
  result.final_pose = ComputeFinalPose(result.X_WC, config.roi_center_W);
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace unveil
