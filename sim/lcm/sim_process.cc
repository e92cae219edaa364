#include "sim/lcm/sim_process.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "lib/common/check.h"
#include "lib/common/field_table.h"
#include "lib/common/ticks.h"
#include "lib/lcm/channels.h"
#include "lib/lcm/translators.h"
#include "sim/study/run_files.h"

namespace unveil {
namespace {

// Watches the servo's status and parameters, as a monitor on the bus would.
struct ServoMonitor {
  std::optional<ServoStatus> last;
  std::optional<ServoParams> params;
  void HandleStatus(const lcm::ReceiveBuffer* buffer, const std::string&) {
    servo_status_t m;
    std::string why;
    if (!DecodeMessage(buffer->data, buffer->data_size, &m, &why)) return;
    if (auto s = FromStatusMessage(m, &why)) last = *s;
  }
  void HandleParams(const lcm::ReceiveBuffer* buffer, const std::string&) {
    servo_params_t m;
    std::string why;
    if (!DecodeMessage(buffer->data, buffer->data_size, &m, &why)) return;
    if (auto p = FromParamsMessage(m, &why)) params = *p;
  }
};

// The wall-clock schedule of the steps. More than a period late (the
// machine was busy), the schedule slips rather than catching up with a burst
// of states, which no real robot sends and which overflows the subscribers'
// queues: simulated time then lags the wall clock. A shorter delay is made
// up within the next step.
struct Pacer {
  Pacer(std::chrono::steady_clock::time_point start, double period_s)
      : next(start),
        period(std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(period_s))) {}
  // Sleeps until the next step is due.
  void Wait() {
    next += period;
    const auto now = std::chrono::steady_clock::now();
    max_lag_s = std::max(max_lag_s, std::chrono::duration<double>(now - next).count());
    if (now - next > period) {
      next = now;
      ++late_steps;
    }
    std::this_thread::sleep_until(next);
  }
  std::chrono::steady_clock::time_point next;
  std::chrono::steady_clock::duration period;
  long long late_steps{0};  // steps that started over a period behind the wall clock
  double max_lag_s{0.0};    // the most a step was behind its schedule
};

// run.json: the summary, and the parameters the servo ran with, as it
// published them (the rates and the time limit are the simulator's).
void FinishRecord(const SimNode& sim, const SimNodeConfig& config, const SimProcessOptions& options,
                  const SimProcessResult& result, const std::optional<ServoParams>& servo, RunRecordWriter* writer) {
  const bool settled = result.settled_at >= 0.0;
  RunSummary summary = SummarizeRun(sim.first_frame(), sim.last_frame(), result.final_pose, settled,
                                    settled ? result.quiet_since : std::min(options.t_max, result.time),
                                    sim.counters().frames,
                                    sim.counters().states, result.wall_time_s);
  summary.collisions = result.collisions;
  summary.joint_limit_steps = result.joint_limit_steps;
  summary.late_steps = result.late_steps;
  summary.max_lag_s = result.max_lag_s;
  const FieldTable<SimProcessOptions> fields = {
      {"camera_rate", "Hz", 0, [&config](const SimProcessOptions&) -> FieldValue { return config.camera_rate; }},
      {"control_rate", "Hz", 0, [&config](const SimProcessOptions&) -> FieldValue { return config.control_rate; }},
      MemberField("t_max", "s", &SimProcessOptions::t_max)};
  nlohmann::ordered_json parameters = ToNestedJsonObject(options, fields);
  if (servo) {
    parameters["controller"] = servo->controller;
    parameters.update(nlohmann::ordered_json::parse(servo->parameters_json));
  } else {
    parameters["controller"] = nullptr;  // none received: run.json says so rather than guess
  }
  writer->Finish(ExperimentSetupJson(config.scene, config.segmentation), parameters, summary, sim.first_frame(),
                 sim.last_frame());
}

}  // namespace

void SimProcessOptions::Validate() const {
  UNVEIL_THROW_UNLESS(t_max > 0.0, "--t-max must be > 0 s (inf: until a stop), got " << t_max);
  UNVEIL_THROW_UNLESS(speed > 0.0 && speed <= 100.0, "--speed must be in (0, 100], got " << speed);
}

SimProcessResult RunSimProcess(lcm::LCM* bus, SimNode* sim, const SimNodeConfig& config,
                               const SimProcessOptions& options, const std::function<bool()>& stop_requested,
                               const std::function<void()>& each_second) {
  options.Validate();
  ServoMonitor monitor;
  lcm::Subscription* status_subscription =
      bus->subscribe(kServoStatusChannel, &ServoMonitor::HandleStatus, &monitor);
  lcm::Subscription* params_subscription =
      bus->subscribe(kServoParamsChannel, &ServoMonitor::HandleParams, &monitor);
  std::unique_ptr<RunRecordWriter> writer;
  if (options.out) writer = std::make_unique<RunRecordWriter>(*options.out);
  const auto wall_start = std::chrono::steady_clock::now();
  Pacer pacer(wall_start, 1.0 / (config.control_rate * options.speed));
  int last_second = -1;
  double settled_at = -1.0;  // when the servo first said "settled"
  double quiet_since = -1.0; // ... and since when, by its settle detector (s)
  const long long steps = PeriodsToCover(options.t_max, 1.0 / config.control_rate);
  RunMetrics metrics;  // the collision accounting and the joint limits
  while (!stop_requested() && sim->step() < steps) {
    StepRecord row;
    Joints q;
    const int handled = sim->LockStep(bus, [&]() {
      // The run's record: the arm and camera from here, the controller's
      // figures from the servo's last status (the cloud sizes from the frame).
      if (monitor.last) row.diagnostics = monitor.last->diagnostics;
      sim->Record(&row);
      row.dist_roi = (row.X_WC.inverse() * config.scene.roi_center_W).norm();
      const bool settled = monitor.last && monitor.last->state == ServoState::kSettled;
      if (settled && settled_at < 0.0) {
        settled_at = sim->time();
        quiet_since = monitor.last->quiet_since_utime * 1e-6;
      }
      q = sim->q();
      return !(options.stop_when_settled && settled);
    });
    if (handled < 0) break;
    row.twist = sim->executed_twist();  // what the arm executed at this step
    sim->arm().Record(&row);            // (and what it touched there)
    row.arm->q = q;                     // the joints at the step, before it moved
    metrics.Add(row);
    if (writer) writer->Row(row);
    if (static_cast<int>(sim->time()) != last_second) {
      last_second = static_cast<int>(sim->time());
      if (each_second) each_second();
    }
    pacer.Wait();
  }
  sim->FinishFrame();  // the frame still rendering, if any, is the last one seen
  bus->unsubscribe(status_subscription);
  bus->unsubscribe(params_subscription);
  SimProcessResult result;
  result.time = sim->time();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.late_steps = pacer.late_steps;
  result.max_lag_s = pacer.max_lag_s;
  result.settled_at = settled_at;
  result.quiet_since = quiet_since;
  result.have_servo_params = monitor.params.has_value();
  result.final_pose = ComputeFinalPose(sim->X_WC(), config.scene.roi_center_W);
  if (metrics.collisions) result.collisions = metrics.collisions->Summary();
  result.joint_limit_steps = metrics.joint_limit_steps;
  if (writer) FinishRecord(*sim, config, options, result, monitor.params, writer.get());
  return result;
}

}  // namespace unveil
