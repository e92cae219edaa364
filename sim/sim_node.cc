#include "sim/sim_node.h"

#include <cmath>

#include "lib/lcm/channels.h"
#include "lib/lcm/translators.h"
#include "lib/lcm/twist_translator.h"

namespace unveil {

SimNode::SimNode(lcm::LCM* bus, const SimNodeConfig& config)
    : bus_(bus), config_(config), robot_(RobotOf(config.scene)),
      camera_(std::make_unique<RaycastCamera>(config.scene.primitives, config.scene.camera)),
      q_(config.scene.start_joints), fault_rng_(config.fault_seed) {
  subscription_ = bus_->subscribe(kTwistChannel, &SimNode::OnTwist, this);
}

SimNode::~SimNode() { bus_->unsubscribe(subscription_); }

std::int64_t SimNode::utime() const {
  return static_cast<std::int64_t>(std::llround(time() * 1e6));
}

Eigen::Isometry3d SimNode::X_WC() const { return CameraPose(robot_, q_); }

void SimNode::Publish() {
  const Eigen::Isometry3d X = X_WC();
  published_frame_ = false;
  if (IsFrameStep(step_, config_.camera_rate, config_.control_rate)) {
    published_frame_ = true;
    StampedCloud cloud;
    last_ = ObserveScene(camera_.get(), X, config_.segmentation, time(), &cloud.points.ooi_C,
                         &cloud.points.obstacle_C);
    if (step_ == 0) first_ = last_;
    cloud.utime = utime();
    cloud.frame = counters_.frames++;
    cloud.X_WC = X;
    cloud.intrinsics = last_.frame.intrinsics;
    cloud.width = last_.frame.bgr.cols;
    cloud.height = last_.frame.bgr.rows;
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    if (uniform(fault_rng_) < config_.cloud_loss) {
      ++counters_.clouds_lost;
    } else {
      delayed_.emplace_back(time() + config_.cloud_delay, ToCloudMessage(cloud));
    }
  }
  while (!delayed_.empty() && delayed_.front().first <= time() + 1e-9) {
    bus_->publish(kCloudChannel, &delayed_.front().second);
    ++counters_.clouds_published;
    delayed_.pop_front();
  }
  RobotState state;
  state.utime = utime();
  state.q = q_;
  state.qdot = qdot_;
  state.X_WC = X;
  state.stopped = stopped_;
  const robot_state_t message = ToRobotStateMessage(state);
  bus_->publish(kRobotStateChannel, &message);
  ++counters_.states;
}

void SimNode::OnTwist(const lcm::ReceiveBuffer* buffer, const std::string&) {
  twist_t message;
  const bool decoded = message.decode(buffer->data, 0, static_cast<int>(buffer->data_size)) >= 0;
  const auto twist = decoded ? FromTwistMessage(message) : std::nullopt;
  if (!twist) {
    ++counters_.bad_twists;
    counters_.last_error = decoded ? "UNVEIL_TWIST: a field is not finite"
                                   : "UNVEIL_TWIST: does not decode as twist_t (wrong type or truncated)";
    return;
  }
  ++counters_.twists;
  command_ = *twist;
  command_time_ = time();
}

void SimNode::Advance() {
  const double dt = 1.0 / config_.control_rate;
  stopped_ = command_time_ < 0.0 || time() - command_time_ > config_.command_timeout + 1e-9;
  executed_ = stopped_ ? Twist::Zero() : command_;
  if (stopped_) ++counters_.stopped_steps;
  joints_ = ComputeJointVelocity(robot_, q_, executed_);
  qdot_ = joints_.qdot;
  ApplyJointCommand(robot_, joints_, dt, &q_);
  ++step_;
}

}  // namespace unveil
