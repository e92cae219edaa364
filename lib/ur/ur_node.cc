#include "lib/ur/ur_node.h"

#include <cerrno>
#include <cstring>

#include <unistd.h>

#include <unveil/robot_status_t.hpp>

#include "lib/common/check.h"
#include "lib/common/ticks.h"
#include "lib/lcm/channels.h"
#include "lib/lcm/translators.h"

namespace unveil {

const char* UrDriverModeName(UrDriverMode mode) {
  switch (mode) {
    case UrDriverMode::kMoving: return "moving";
    case UrDriverMode::kStopped: return "stopped";
    case UrDriverMode::kHalted: return "halted";
  }
  return "?";
}

namespace {

FieldTable<UrNodeStep> MakeStepFields() {
  using R = UrNodeStep;
  FieldTable<R> t;
  t.push_back({"utime", "us", 0, [](const R& r) -> FieldValue { return static_cast<long long>(r.utime); }});
  t.push_back({"safety_mode", "", 0, [](const R& r) -> FieldValue { return static_cast<long long>(r.safety_mode); }});
  t.push_back({"robot_mode", "", 0, [](const R& r) -> FieldValue { return static_cast<long long>(r.robot_mode); }});
  t.push_back({"mode", "", 0, [](const R& r) -> FieldValue { return std::string(UrDriverModeName(r.mode)); }});
  for (int j = 0; j < 6; ++j) {
    t.push_back({"qdot" + std::to_string(j + 1), "rad/s", 0, [j](const R& r) -> FieldValue { return r.qdot[j]; }});
  }
  t.push_back({"accepted_utime", "us", 0, [](const R& r) -> FieldValue {
                 if (!r.accepted_utime) return kMissing;
                 return static_cast<long long>(*r.accepted_utime);
               }});
  t.push_back({"twists", "", 0, [](const R& r) -> FieldValue { return r.twists; }});
  t.push_back({"stale_twists", "", 0, [](const R& r) -> FieldValue { return r.stale_twists; }});
  t.push_back({"bad_twists", "", 0, [](const R& r) -> FieldValue { return r.bad_twists; }});
  return t;
}

void WriteAll(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    UNVEIL_THROW_UNLESS(n > 0, "command pipe: write failed: " << std::strerror(errno) << " (the bridge has gone)");
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

const FieldTable<UrNodeStep>& UrNodeStepFields() {
  static const FieldTable<UrNodeStep> table = MakeStepFields();
  return table;
}

UrNode::UrNode(lcm::LCM* bus, const Ur5eModel& model, const UrNodeConfig& config)
    : bus_(bus), config_(config), driver_(model, config.driver) {
  UNVEIL_THROW_UNLESS(std::isfinite(config.status_period) && config.status_period > 0.0,
                      "the status period must be > 0 s, got " << config.status_period);
  subscription_ = bus_->subscribe(kTwistChannel, &UrNode::OnTwist, this);
}

UrNode::~UrNode() { bus_->unsubscribe(subscription_); }

void UrNode::OnTwist(const lcm::ReceiveBuffer* buffer, const std::string&) {
  std::string why;
  const TwistVerdict verdict =
      ReceiveTwist(buffer->data, buffer->data_size, driver_.now_us(), driver_.watchdog(), &why);
  driver_.Count(verdict);
  if (verdict != TwistVerdict::kAccepted) last_error_ = std::string(kTwistChannel) + ": " + why;
}

UrCommand UrNode::Handle(const UrState& state, UrNodeStep* row) {
  while (bus_->handleTimeout(0) > 0) {
  }
  const UrCommand command = driver_.Step(state);
  RobotState published;
  published.utime = state.utime;
  published.q = state.q;
  published.qdot = state.qdot;
  published.X_WC = CameraPose(driver_.model(), state.q);
  published.stopped = !command.speed;
  if (state.q.allFinite() && state.qdot.allFinite()) {
    const robot_state_t message = ToRobotStateMessage(published);
    bus_->publish(kRobotStateChannel, &message);
  }
  PublishStatus(state);
  if (row) {
    row->utime = state.utime;
    row->safety_mode = state.safety_mode;
    row->robot_mode = state.robot_mode;
    row->mode = command.mode;
    row->qdot = command.qdot;
    row->accepted_utime = driver_.watchdog()->accepted_us();
    row->twists = driver_.counters().twists;
    row->stale_twists = driver_.counters().stale_twists;
    row->bad_twists = driver_.counters().bad_twists;
  }
  return command;
}

void UrNode::PublishStatus(const UrState& state) {
  const bool due = !status_utime_ || driver_.mode() != status_mode_ ||
                   static_cast<double>(SaturatingDifference(state.utime, *status_utime_)) >=
                       config_.status_period * 1e6 - 0.5 ||
                   state.utime < *status_utime_;
  if (!due) return;
  status_utime_ = state.utime;
  status_mode_ = driver_.mode();
  const UrDriverCounters& c = driver_.counters();
  robot_status_t m;
  m.utime = state.utime;
  // (+: the generated constants are declared, not defined: read their values.)
  m.mode = driver_.mode() == UrDriverMode::kMoving    ? +robot_status_t::MOVING
           : driver_.mode() == UrDriverMode::kStopped ? +robot_status_t::STOPPED
                                                      : +robot_status_t::HALTED;
  m.dry_run = config_.dry_run ? 1 : 0;
  m.safety_mode = state.safety_mode;
  m.robot_mode = state.robot_mode;
  m.states = c.states;
  m.twists = c.twists;
  m.bad_twists = c.bad_twists;
  m.stale_twists = c.stale_twists;
  m.stopped_steps = c.stopped_steps;
  m.bad_states = c.bad_states;
  m.max_joint_speed = driver_.model().max_joint_speed;
  m.reason = driver_.reason();
  bus_->publish(kRobotStatusChannel, &m);
}

long long RunUrNode(UrStateReader* states, int out_fd, UrNode* node, CsvTableWriter<UrNodeStep>* log,
                    const std::function<void()>& each_second) {
  OncePerSecond second;
  while (const std::optional<UrState> state = states->Next()) {
    UrNodeStep row;
    const UrCommand command = node->Handle(*state, log ? &row : nullptr);
    WriteAll(out_fd, EncodeUrCommand(command));
    if (log) log->Write(row);
    if (second.Due(state->utime) && each_second) each_second();
  }
  return states->states_read();
}

}  // namespace unveil
