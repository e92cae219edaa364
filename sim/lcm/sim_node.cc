#include "sim/lcm/sim_node.h"

#include <chrono>
#include <cmath>
#include <memory>

#include "lib/common/check.h"
#include "lib/common/ticks.h"
#include "lib/lcm/channels.h"
#include "lib/lcm/translators.h"
#include "lib/lcm/twist_translator.h"

namespace unveil {

SimNode::SimNode(lcm::LCM* bus, const SimNodeConfig& config)
    : bus_(bus), config_(config), arm_(RobotOf(config.scene), config.scene.start_joints),
      camera_(std::make_unique<CameraSensor>(config.scene.geometry, config.scene.camera, config.segmentation,
                                             config.faults, config.depth_cleaning)),
      fault_rng_(config.fault_seed) {
  config.Validate();
  watchdog_ = CommandWatchdog(UtimeOf(WholePeriods(config.command_timeout, 1.0 / config.control_rate)));
  delay_steps_ = PeriodsToCover(config.cloud_delay, 1.0 / config.control_rate);
  if (config.account_collisions) {
    arm_.MonitorCollisions(std::make_shared<const SceneCollision>(config.scene.geometry), config.scene.bodies);
  }
  subscription_ = bus_->subscribe(kTwistChannel, &SimNode::OnTwist, this);
}

void SimNodeConfig::Validate() const {
  UNVEIL_THROW_UNLESS(std::isfinite(control_rate) && control_rate >= 10.0 && control_rate <= 10000.0,
                      "the control rate must be in [10, 10000] Hz, got " << control_rate);
  UNVEIL_THROW_UNLESS(camera_rate > 0.0, "the camera rate must be > 0, got " << camera_rate);
  UNVEIL_THROW_UNLESS(std::isfinite(command_timeout) && command_timeout >= 0.0 && command_timeout <= 10.0,
                      "the command timeout must be in [0, 10] s, got " << command_timeout);
  UNVEIL_THROW_UNLESS(std::isfinite(cloud_delay) && cloud_delay >= 0.0 && cloud_delay <= 10.0,
                      "the cloud delay must be in [0, 10] s, got " << cloud_delay);
  UNVEIL_THROW_UNLESS(cloud_loss >= 0.0 && cloud_loss <= 1.0, "the cloud loss must be in [0, 1], got " << cloud_loss);
}

SimNode::~SimNode() {
  if (rendering_.valid()) rendering_.wait();  // it uses camera_
  bus_->unsubscribe(subscription_);
}

double SimNode::TimeOf(long long step) const { return static_cast<double>(step) / config_.control_rate; }

std::int64_t SimNode::UtimeOf(long long step) const {
  return static_cast<std::int64_t>(std::llround(TimeOf(step) * 1e6));
}

Eigen::Isometry3d SimNode::X_WC() const { return arm_.X_WC(); }

SimNode::Capture SimNode::Take(const Eigen::Isometry3d& X_WC, long long step, long long frame) {
  Capture capture;
  capture.step = step;
  StampedCloud cloud;
  ClassifiedCloud seen = *camera_->Observe(X_WC, TimeOf(step));
  capture.observed = camera_->last();
  cloud.points.ooi_C = std::move(seen.ooi_C);
  cloud.points.obstacle_C = std::move(seen.obstacle_C);
  cloud.utime = UtimeOf(step);  // the exposure's time and pose, not the delivery's
  cloud.frame = frame;
  cloud.X_WC = X_WC;
  cloud.intrinsics = capture.observed.frame.intrinsics;
  cloud.width = capture.observed.frame.bgr.cols;
  cloud.height = capture.observed.frame.bgr.rows;
  capture.message = ToCloudMessage(cloud);
  return capture;
}

void SimNode::Deliver(Capture capture) {
  published_frame_ = true;
  if (capture.message.frame == 0) first_ = capture.observed;
  last_ = std::move(capture.observed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  if (uniform(fault_rng_) < config_.cloud_loss) {
    ++counters_.clouds_lost;
  } else {
    delayed_.emplace_back(capture.step + delay_steps_, std::move(capture.message));
  }
}

void SimNode::Publish() {
  const Eigen::Isometry3d X = X_WC();
  published_frame_ = false;
  if (rendering_.valid() && rendering_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    Deliver(rendering_.get());  // first, so that a frame finished by now does not make the next one skip
  }
  if (IsFrameStep(step_, config_.camera_rate, config_.control_rate)) {
    if (!config_.async_camera) {
      Deliver(Take(X, step_, counters_.frames++));
    } else if (rendering_.valid()) {
      ++counters_.frames_skipped;
    } else {
      rendering_ = std::async(std::launch::async, &SimNode::Take, this, X, step_, counters_.frames++);
    }
  }
  while (!delayed_.empty() && delayed_.front().first <= step_) {
    bus_->publish(kCloudChannel, &delayed_.front().second);
    ++counters_.clouds_published;
    delayed_.pop_front();
  }
  RobotState state;
  state.utime = utime();
  state.q = arm_.q();
  state.qdot = qdot_;
  state.X_WC = X;
  state.stopped = stopped_;
  const robot_state_t message = ToRobotStateMessage(state);
  bus_->publish(kRobotStateChannel, &message);
  ++counters_.states;
}

void SimNode::Record(StepRecord* row) const {
  row->step = counters_.states - 1;
  row->t = time();
  row->X_WC = X_WC();
  row->new_frame = published_frame_;
  row->diagnostics.n = last_.n_ooi;
  row->diagnostics.m = last_.n_obstacle;
  row->visible_ooi_px = last_.visible_ooi_px;
  row->segmented_ooi_px = last_.segmented_ooi_px;
}

int DrainBus(lcm::LCM* bus) {
  int handled = 0;
  while (bus->handleTimeout(0) > 0) ++handled;
  return handled;
}

int SimNode::LockStep(lcm::LCM* bus, const std::function<bool()>& between) {
  Publish();
  const int handled = DrainBus(bus);
  if (between && !between()) return -1;
  Advance();
  return handled;
}

void SimNode::FinishFrame() {
  if (rendering_.valid()) Deliver(rendering_.get());
}

void SimNode::OnTwist(const lcm::ReceiveBuffer* buffer, const std::string&) {
  // Both clocks count whole microseconds (LCM's utime) of whole steps.
  std::string why;
  const TwistVerdict verdict = ReceiveTwist(buffer->data, buffer->data_size, utime(), &watchdog_, &why);
  if (verdict == TwistVerdict::kAccepted) {
    ++counters_.twists;
    return;
  }
  ++(verdict == TwistVerdict::kStale ? counters_.stale_twists : counters_.bad_twists);
  counters_.last_error = std::string(kTwistChannel) + ": " + why;
}

void SimNode::Advance() {
  const double dt = 1.0 / config_.control_rate;
  stopped_ = watchdog_.Stopped(utime());
  executed_ = watchdog_.Command(utime());
  if (stopped_) ++counters_.stopped_steps;
  arm_.SetVelocity(executed_);
  qdot_ = arm_.command().qdot;
  arm_.Advance(dt);
  ++step_;
}

}  // namespace unveil
