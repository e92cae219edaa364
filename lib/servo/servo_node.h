#pragma once
/// @file
/// The servo as an LCM node: it takes the classified cloud (UNVEIL_CLOUD)
/// and the robot state (UNVEIL_ROBOT_STATE), runs the unveiling task on
/// every state, and answers the newest with a twist (UNVEIL_TWIST): a
/// state is answered when no message waits behind it on the bus (or at
/// Answer()); one that a newer state superseded while the servo was busy
/// is counted and never answered, so a servo that falls behind (a map
/// update, a loaded machine) answers the arm's present, not its backlog.
/// Its status
/// (UNVEIL_SERVO_STATUS) goes out at status_period and on every change of
/// state or reason; its parameters (UNVEIL_SERVO_PARAMS) at start and every
/// second, so that a run's record says what the servo ran with. The settle
/// detector is the servo loop's (lib/loop/settle_detector.h): "settled"
/// while the commanded twist has stayed under settle_threshold for
/// settle_hold, and the status says since when. The bus is injected
/// (memq:// in tests, udpm:// in unveil-servo). Messages that do not decode
/// (wrong type or truncated) or carry NaN are counted and ignored, never
/// thrown through LCM's callback.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json_fwd.hpp>

#include "lib/controller/unveil_task.h"
#include "lib/lcm/translators.h"
#include "lib/loop/control_step.h"
#include "lib/loop/roi_file.h"
#include "lib/robot/robot_cell.h"
#include "lib/safety/safety_filter.h"
#include "lib/servo/lcm_cloud_sensor.h"

namespace unveil {

struct ServoNodeConfig {
  UnveilTaskParams task{UnveilTaskParams::PaperExperiment()};
  Eigen::Vector3d roi_center_W{Eigen::Vector3d::Zero()};
  double settle_threshold{kSettleThreshold};  ///< ‖twist‖ below this ...
  double settle_hold{kSettleHold};            ///< ... for this long (s): state "settled"
  /// Time between status messages (s; default 50 Hz, enough for lcm-spy's
  /// charts); a change of state or reason is published at once. The status
  /// is computed every cycle (status()); publishing it every cycle would
  /// add 500 messages/s to a bus whose subscribers queue 30 messages each.
  double status_period{0.02};
  double params_period{1.0};  ///< s between parameter messages (and one at start)
  /// Robot states the bus keeps for the servo while it is busy (a map
  /// update, a loaded machine), before it drops any: 1 s at 500 Hz. LCM's
  /// default, 30, is 60 ms of states; the servo runs the task on each queued
  /// state and answers only the newest, so a longer queue costs little.
  int state_queue{500};
  /// The safety filter between the controller and the arm, or none
  /// (lib/safety/safety_filter.h): its map is built from the clouds the
  /// servo takes, its arm is `cell`'s, at the joints of each robot state.
  /// Its speed limits are the task's; its blind zone a D435's
  /// (SafetyParams' defaults: a cloud does not carry its camera's
  /// intrinsics).
  std::optional<SafetyParams> safety;
  RobotCell cell;
  /// With the filter: how far a robot state's camera pose may lie from
  /// the cell's forward kinematics at its joints (m, rad) before the
  /// servo refuses the state (zero twist): the filter would guard an arm
  /// that is not the one moving.
  double cell_tolerance{0.01};
  double cell_tolerance_angle{0.035};
  /// The ROI of a scene or experiment file: its centre, and the task's radius.
  void SetRoi(const RoiDescription& roi);
  /// Every parameter, as published on UNVEIL_SERVO_PARAMS and recorded in run.json.
  nlohmann::ordered_json ParametersJson() const;
};

struct ServoNodeCounters {
  long long clouds{0}, states{0}, twists{0}, statuses{0}, params{0};
  long long bad_clouds{0}, bad_states{0};  ///< undecodable or invalid, ignored
  /// Clouds not newer than the last one taken (late, repeated: their utime,
  /// the exposure's, went back), ignored: the servo keeps the newer view.
  long long out_of_order_clouds{0};
  /// Robot states that a newer one superseded before they were answered
  /// (the task ran on them; no twist went out).
  long long superseded_states{0};
  /// Robot states whose utime went back (a restarted robot or simulator):
  /// the clouds' order starts again from the next cloud.
  long long clock_resets{0};
  /// With the safety filter: the twists it changed, those it set to zero
  /// (its constraints excluded each other), and the robot states refused
  /// because their camera pose disagreed with the cell's kinematics.
  long long safety_changed{0}, safety_infeasible{0}, cell_mismatches{0};
  std::string last_error;
};

class ServoNode {
 public:
  /// Sees every message the node handled (its input, as received) and
  /// published (its twists and statuses), in order: a complete record of the
  /// run for exact offline replay, which a logger on a lossy bus is not (a
  /// twist follows the input the servo had handled when it answered).
  using Recorder = std::function<void(const std::string& channel, const void* data, int size)>;

  ServoNode(lcm::LCM* bus, const ServoNodeConfig& config, Recorder recorder = {});
  ~ServoNode();  ///< unsubscribes: the bus may outlive the node
  ServoNode(const ServoNode&) = delete;
  ServoNode& operator=(const ServoNode&) = delete;
  const ServoNodeCounters& counters() const { return counters_; }
  const UnveilTask& task() const { return task_; }
  const ServoStatus& status() const { return status_; }
  /// The safety filter, when there is one.
  const MapSafetyFilter* safety() const { return safety_.get(); }

  /// Answers the newest robot state not yet answered, if there is one:
  /// its twist (through the safety filter), its status when due or
  /// changed, the parameters when due. True if a twist went out. A state
  /// is answered by itself when nothing waits behind it on the bus; a
  /// loop that drains its bus calls this after the drain (Spin()).
  bool Answer();
  /// Handles what comes within `timeout_ms` and everything queued behind
  /// it, then Answer(): the servo's main loop step. Returns the messages
  /// handled, or < 0 when the bus failed.
  int Spin(int timeout_ms);

 private:
  void OnCloud(const lcm::ReceiveBuffer* buffer, const std::string& channel);
  void OnRobotState(const lcm::ReceiveBuffer* buffer, const std::string& channel);

  template <typename Message>
  void Publish(const char* channel, const Message& message);
  void PublishParams(std::int64_t utime);
  // A robot state the task ran on, with what it commanded then, not yet answered.
  struct Pending {
    RobotState state;
    Twist twist;
    bool ok{false};  // the task's status was kOk
  };
  // The twist to command: the controller's, through the safety filter when
  // there is one (but for a stop for a reason: zero).
  Twist Guarded(const Pending& pending);
  // A message waits on the bus (a newer state may be among them).
  bool MoreQueued() const;

  lcm::LCM* bus_;
  Recorder recorder_;
  std::vector<lcm::Subscription*> subscriptions_;
  ServoNodeConfig config_;
  LcmCloudSensor clouds_;  // the sensor: clouds as they arrive
  UnveilTask task_;
  ServoStatus status_;           // at the last state the task ran on
  ServoStatus answered_status_;  // at the last state answered
  std::optional<Pending> pending_;
  ServoNodeCounters counters_;
  bool ever_ok_{false};
  ControlStep control_;  // the loop's control step
  long long cycle_{0};
  std::int64_t quiet_since_utime_{-1};
  std::int64_t status_utime_{-1};  // utime of the last status published, < 0: none
  std::int64_t params_utime_{-1};  // utime of the last parameters published
  std::optional<std::int64_t> cloud_utime_;  // of the last cloud taken (none after a clock reset)
  std::optional<std::int64_t> state_utime_;  // of the last robot state taken
  std::string params_json_;        // ParametersJson(), dumped once
  std::unique_ptr<MapSafetyFilter> safety_;
};

}  // namespace unveil
