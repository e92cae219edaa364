#pragma once
/// @file
/// unveil-ur's C++ node: the UR5e driver (lib/robot/ur_driver.h) between
/// the bus and the Python bridge on ur_rtde (scripts/unveil_ur.py). For each
/// RTDE state the bridge writes (lib/ur/bridge_records.h) it takes the twists
/// waiting on UNVEIL_TWIST, answers with the command for the state, and
/// publishes the state on UNVEIL_ROBOT_STATE (the camera's pose by the cell's
/// kinematics, as the simulator's node does) and the driver's mode on
/// UNVEIL_ROBOT_STATUS (every status period and at every change). The bus
/// is injected (memq:// in tests).

#include <cstdint>
#include <functional>
#include <optional>

#include <lcm/lcm-cpp.hpp>

#include "lib/common/field_table.h"
#include "lib/robot/ur_driver.h"
#include "lib/ur/bridge_records.h"

namespace unveil {

struct UrNodeConfig {
  UrDriverConfig driver;
  /// The bridge computes the commands and sends none to the arm; the node
  /// says so on the status channel.
  bool dry_run{false};
  double status_period{0.1};  ///< s (10 Hz: for lcm-spy and an operator's console)
};

/// What the node decided for one state: a row of its log (--log).
struct UrNodeStep {
  std::int64_t utime{0};
  int safety_mode{0}, robot_mode{0};
  UrDriverMode mode{UrDriverMode::kStopped};
  Joints qdot{Joints::Zero()};  ///< commanded (0 unless moving)
  std::optional<std::int64_t> accepted_utime;  ///< when the last twist was accepted
  long long twists{0}, stale_twists{0}, bad_twists{0};
};
const FieldTable<UrNodeStep>& UrNodeStepFields();
/// "moving", "stopped", "halted".
const char* UrDriverModeName(UrDriverMode mode);

class UrNode {
 public:
  UrNode(lcm::LCM* bus, const Ur5eModel& model, const UrNodeConfig& config);
  ~UrNode();  ///< unsubscribes: the bus may outlive the node
  UrNode(const UrNode&) = delete;
  UrNode& operator=(const UrNode&) = delete;

  /// One RTDE period: the twists waiting on the bus (judged at the last
  /// state's clock), then the command for `state`; publishes the state and
  /// the status. `row`, when given, gets the period's log row.
  UrCommand Handle(const UrState& state, UrNodeStep* row = nullptr);

  const UrDriver& driver() const { return driver_; }
  /// The last refused twist's reason.
  const std::string& last_error() const { return last_error_; }

 private:
  void OnTwist(const lcm::ReceiveBuffer* buffer, const std::string& channel);
  void PublishStatus(const UrState& state);

  lcm::LCM* bus_;
  lcm::Subscription* subscription_{nullptr};
  UrNodeConfig config_;
  UrDriver driver_;
  std::optional<std::int64_t> status_utime_;
  UrDriverMode status_mode_{UrDriverMode::kStopped};
  std::string last_error_;
};

/// The node's process: states from `states` until they end, each answered
/// with a command record written to `out_fd` (InputError naming the pipe
/// when it cannot be written) and, when `log` is given, a row. `each_second`
/// is called once per second of the states' clock. Returns the states read.
long long RunUrNode(UrStateReader* states, int out_fd, UrNode* node, CsvTableWriter<UrNodeStep>* log,
                    const std::function<void()>& each_second = {});

}  // namespace unveil
