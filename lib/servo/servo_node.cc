#include "lib/servo/servo_node.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include <poll.h>

#include "lib/common/check.h"
#include "lib/lcm/channels.h"
#include "lib/common/field_table.h"
#include "lib/controller/task_params_file.h"
#include "lib/lcm/twist_translator.h"
#include "lib/safety/safety_flags.h"

namespace unveil {

void ServoNodeConfig::SetRoi(const RoiDescription& roi) {
  roi_center_W = roi.center_W;
  task.reaching.roi_radius = roi.radius;
}

nlohmann::ordered_json ServoNodeConfig::ParametersJson() const {
  using C = ServoNodeConfig;
  FieldTable<C> t;
  for (int i = 0; i < 3; ++i) {
    t.push_back({"roi_center_W[" + std::to_string(i) + "]", "m", 0,
                 [i](const C& c) -> FieldValue { return c.roi_center_W[i]; }});
  }
  t.push_back(MemberField("settle_threshold", "", &C::settle_threshold));
  t.push_back(MemberField("settle_hold", "s", &C::settle_hold));
  t.push_back(MemberField("status_period", "s", &C::status_period));
  t.push_back(MemberField("state_queue", "", &C::state_queue));
  nlohmann::ordered_json json = TaskParamsJson(task);
  json.update(ToNestedJsonObject(*this, t));
  json["safety"] = SafetyParamsJson(safety);
  return json;
}

ServoNode::ServoNode(lcm::LCM* bus, const ServoNodeConfig& config, Recorder recorder)
    : bus_(bus), recorder_(std::move(recorder)), config_(config), task_(config.task),
      control_(config.roi_center_W, config.settle_threshold, config.settle_hold, config.task.control_period),
      params_json_(config.ParametersJson().dump()) {
  UNVEIL_THROW_UNLESS(!FindController(config.task.controller)->NeedsScene(config.task.own.at(config.task.controller)),
                      "--controller " << ControllerSpecOf(config.task.controller, config.task.own.at(config.task.controller))
                                      << " scores views of a simulated scene: the servo has none");
  if (config.safety) {
    SafetyParams p = *config.safety;
    p.max_linear_speed = config.task.max_linear_speed;
    p.max_angular_speed = config.task.max_angular_speed;
    safety_ = std::make_unique<MapSafetyFilter>(config.cell.model, Ur5eBodies(config.cell.model, config.cell.bodies), p,
                                                config.cell.planes);
  }
  subscriptions_.push_back(bus_->subscribe(kCloudChannel, &ServoNode::OnCloud, this));
  subscriptions_.push_back(bus_->subscribe(kRobotStateChannel, &ServoNode::OnRobotState, this));
  UNVEIL_THROW_UNLESS(config.state_queue >= 1, "state_queue must be >= 1, got " << config.state_queue);
  subscriptions_.back()->setQueueCapacity(config.state_queue);
  PublishParams(0);
}

void ServoNode::PublishParams(std::int64_t utime) {
  ServoParams params;
  params.utime = utime;
  params.controller = config_.task.controller;
  params.parameters_json = params_json_;
  Publish(kServoParamsChannel, ToParamsMessage(params));
  ++counters_.params;
  params_utime_ = utime;
}

ServoNode::~ServoNode() {
  for (lcm::Subscription* s : subscriptions_) bus_->unsubscribe(s);
}

template <typename Message>
void ServoNode::Publish(const char* channel, const Message& message) {
  const std::vector<char> bytes = Encode(message);  // once, for the bus and the recorder
  bus_->publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
  if (recorder_) recorder_(channel, bytes.data(), static_cast<int>(bytes.size()));
}

void ServoNode::OnCloud(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
  if (recorder_) recorder_(channel, buffer->data, static_cast<int>(buffer->data_size));
  std::string why;
  if (!clouds_.Receive(*buffer, &why)) {
    ++counters_.bad_clouds;
    counters_.last_error = std::string(kCloudChannel) + ": " + why;
    return;
  }
  // A cloud exposed no later than the one in use is older news (reordered
  // on the bus, or sent twice): taking it would turn v_c2 back to a past view.
  const std::int64_t utime = *clouds_.pending_utime();
  // The message carries its own capture time and pose.
  const std::optional<ClassifiedCloud> cloud = clouds_.Take();
  if (cloud_utime_ && utime <= *cloud_utime_) {
    ++counters_.out_of_order_clouds;
    counters_.last_error = std::string(kCloudChannel) + ": utime " + std::to_string(utime) +
                           " is not after the last cloud's " + std::to_string(*cloud_utime_) + " (late or repeated)";
    return;
  }
  cloud_utime_ = utime;
  ++counters_.clouds;
  try {
    ControlStep::TakeCloud(*cloud, &task_);
    if (safety_) safety_->AddCloud(*cloud);
  } catch (const InputError& e) {  // never through LCM's callback
    ++counters_.bad_clouds;
    counters_.last_error = std::string(kCloudChannel) + ": " + e.what();
  }
  // A state that waited behind this cloud goes out with its map.
  if (pending_ && !MoreQueued()) Answer();
}

void ServoNode::OnRobotState(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
  if (recorder_) recorder_(channel, buffer->data, static_cast<int>(buffer->data_size));
  robot_state_t message;
  std::string why;
  const bool decoded = DecodeMessage(buffer->data, buffer->data_size, &message, &why);
  const auto state = decoded ? FromRobotStateMessage(message, &why) : std::nullopt;
  if (!state) {
    ++counters_.bad_states;
    counters_.last_error = std::string(kRobotStateChannel) + ": " + why;
    return;  // no cycle: the arm stops by itself when commands stop coming
  }
  ++counters_.states;
  if (state_utime_ && state->utime < *state_utime_) {
    // The robot's clock went back: it (or the simulator) restarted. Clouds
    // stamped by the new clock are then older than the last one; the first
    // to come sets the order again.
    ++counters_.clock_resets;
    cloud_utime_.reset();
  }
  state_utime_ = state->utime;
  const long long cycle = cycle_++;
  const bool settled = control_.Command(cycle, state->X_WC, &task_, nullptr);  // (its status is its record)
  ever_ok_ = ever_ok_ || task_.status() == TaskStatus::kOk;
  // The utime of the quiet stretch's first cycle (that state's own).
  const long long quiet_since = control_.settle().quiet_since();
  if (quiet_since < 0) {
    quiet_since_utime_ = -1;
  } else if (quiet_since == cycle) {
    quiet_since_utime_ = state->utime;
  }
  status_ = MakeServoStatus(task_, control_.p_r_C().norm(), settled, ever_ok_, state->utime, quiet_since_utime_);
  if (pending_) ++counters_.superseded_states;
  pending_ = Pending{*state, task_.twist(), task_.status() == TaskStatus::kOk};
  if (!MoreQueued()) Answer();
}

bool ServoNode::MoreQueued() const {
  // (memq and udpm: the descriptor is readable while a message is queued.)
  pollfd fd{bus_->getFileno(), POLLIN, 0};
  return fd.fd >= 0 && poll(&fd, 1, 0) > 0;
}

int ServoNode::Spin(int timeout_ms) {
  int handled = 0;
  int r = bus_->handleTimeout(timeout_ms);
  while (r > 0) {
    ++handled;
    r = bus_->handleTimeout(0);
  }
  Answer();
  return r < 0 ? r : handled;
}

bool ServoNode::Answer() {
  if (!pending_) return false;
  const Pending pending = std::move(*pending_);
  pending_.reset();
  const std::int64_t utime = pending.state.utime;
  Publish(kTwistChannel, ToTwistMessage(Guarded(pending), utime));
  ++counters_.twists;
  // status_ is this state's: the pending state is always the newest.
  const bool changed = status_.state != answered_status_.state ||
                       status_.diagnostics.status != answered_status_.diagnostics.status;
  answered_status_ = status_;
  // (A clock that went back, a restarted robot, starts the period again.)
  const bool due = status_utime_ < 0 || utime < status_utime_ ||
                   static_cast<double>(utime - status_utime_) >= config_.status_period * 1e6 - 0.5;
  if (changed || due) {
    Publish(kServoStatusChannel, ToStatusMessage(status_));
    ++counters_.statuses;
    status_utime_ = utime;
  }
  if (utime < params_utime_ || static_cast<double>(utime - params_utime_) >= config_.params_period * 1e6 - 0.5) {
    PublishParams(utime);
  }
  return true;
}

Twist ServoNode::Guarded(const Pending& pending) {
  // A stop for a reason (stale or invalid input) stays zero: the filter
  // would move an arm inside its margin away, on a map that may be old.
  if (!safety_ || !pending.ok) return pending.twist;
  const RobotState& state = pending.state;
  const Eigen::Isometry3d X_WC = CameraPose(config_.cell.model, state.q);
  const double offset = (X_WC.translation() - state.X_WC.translation()).norm();
  const double angle = Eigen::AngleAxisd(X_WC.linear().transpose() * state.X_WC.linear()).angle();
  if (!(offset <= config_.cell_tolerance && angle <= config_.cell_tolerance_angle)) {
    ++counters_.cell_mismatches;
    char what[160];
    std::snprintf(what, sizeof(what), ": the camera pose is %.3f m and %.1f deg from the cell's kinematics at q",
                  offset, angle * 180.0 / M_PI);
    counters_.last_error = std::string(kRobotStateChannel) + what + " (robot: base, camera: mount); zero commanded";
    return Twist::Zero();
  }
  const Twist safe = safety_->FilterAt(pending.twist, state.q);
  counters_.safety_changed += safety_->last().changed ? 1 : 0;
  counters_.safety_infeasible += safety_->last().feasible ? 0 : 1;
  return safe;
}

}  // namespace unveil
