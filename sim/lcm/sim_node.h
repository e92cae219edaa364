#pragma once
/// @file
/// The simulated robot and camera as an LCM node, speaking what a real UR5e
/// driver and camera driver would: the robot state (UNVEIL_ROBOT_STATE) every
/// control period, the classified cloud (UNVEIL_CLOUD) at the camera rate,
/// and twist commands (UNVEIL_TWIST) executed through the arm's speed
/// interface. Like a real UR, it stops the arm when no valid command has
/// arrived for command_timeout and resumes when commands come again.
/// Simulated time advances only by Advance(): a test can run it in lock
/// step, unveil-sim paces it in real time.
///
/// With async_camera, a frame is rendered on a worker thread from the pose at
/// its capture step while the control loop keeps publishing states at its
/// rate, as a real camera's frames arrive some time after their exposure,
/// stamped with it. Rendering in the control thread would stall the states for
/// the render time (30-60 ms here) and then send a burst of 30 of them, which
/// overflows LCM's default 30-message subscription queues (lcm-logger's among
/// them) and drops messages. A frame that falls due while the previous one is
/// still rendering is skipped and counted, as a camera driver drops frames.

#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <random>
#include <utility>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "lib/controller/types.h"
#include <unveil/labelled_cloud_t.hpp>

#include "lib/loop/servo_loop.h"
#include "lib/robot/command_watchdog.h"
#include "sim/camera_sensor.h"
#include "sim/scene_file.h"
#include "sim/ur5e_robot.h"

namespace unveil {

struct SimNodeConfig {
  SceneDescription scene;
  /// The camera's perception, as in the in-process experiment
  /// (ClosedLoopConfig): its segmentation, a real camera's faults (depth
  /// artefacts, vine-noisy's segmentation errors) and the depth cleaning.
  SegmentationParams segmentation{SimulatedCameraSegmentation()};
  PerceptionFaults faults;
  DepthCleaning depth_cleaning;
  double camera_rate{kCameraRate};            ///< Hz
  double control_rate{1.0 / kControlPeriod};  ///< Hz
  double command_timeout{0.1};   ///< s without a valid command: stop
  // Fault injection, for tests of the servo: clouds lost or late on the way.
  double cloud_loss{0.0};        ///< probability that a cloud is not published
  double cloud_delay{0.0};       ///< s between a frame's capture and its publication
  unsigned fault_seed{1};
  bool async_camera{false};      ///< render on a worker thread (see above)
  /// Count what the arm and camera touch (lib/loop/contact.h): each
  /// state's bodies against the scene and the arm itself, as every closed
  /// loop does (unveil-sim's summary and run.json).
  bool account_collisions{true};
  /// Throws InputError naming the first invalid field.
  void Validate() const;
};

struct SimNodeCounters {
  long long frames{0}, states{0}, twists{0}, bad_twists{0}, stopped_steps{0};
  /// Twists computed for a robot state older than command_timeout (a servo
  /// that stalled and works through its backlog), or for a state of another
  /// clock (stamped later than now): not executed.
  long long stale_twists{0};
  long long clouds_lost{0}, clouds_published{0};
  long long frames_skipped{0};  ///< async_camera: due while the last one was rendering
  std::string last_error;

  /// The counts of two runs (a simulator restarted) added; the later error kept.
  SimNodeCounters& operator+=(const SimNodeCounters& o) {
    frames += o.frames;
    states += o.states;
    twists += o.twists;
    bad_twists += o.bad_twists;
    stopped_steps += o.stopped_steps;
    stale_twists += o.stale_twists;
    clouds_lost += o.clouds_lost;
    clouds_published += o.clouds_published;
    frames_skipped += o.frames_skipped;
    if (!o.last_error.empty()) last_error = o.last_error;
    return *this;
  }
};

/// Hands every message waiting on `bus` to its subscribers, without
/// waiting; returns how many were handled.
int DrainBus(lcm::LCM* bus);

class SimNode {
 public:
  SimNode(lcm::LCM* bus, const SimNodeConfig& config);
  ~SimNode();  ///< unsubscribes: the bus may outlive the node
  SimNode(const SimNode&) = delete;
  SimNode& operator=(const SimNode&) = delete;

  /// Publishes the robot state at the current time, and a cloud when a
  /// camera frame is due.
  void Publish();
  /// One control period with the latest valid command (zero after the timeout).
  void Advance();
  /// One control period in lock step with every node on `bus` (the
  /// simulator process and the in-process tests): Publish(), then every
  /// subscriber handles what came (DrainBus()), then `between` (when given;
  /// false: stop before the arm moves), then Advance(). Returns the messages
  /// handled, or -1 when `between` stopped it.
  int LockStep(lcm::LCM* bus, const std::function<bool()>& between = {});
  /// async_camera, at the end of a run: waits for the frame being rendered and
  /// takes it as the last frame (it is not published).
  void FinishFrame();

  long long step() const { return step_; }
  double time() const { return TimeOf(step_); }
  std::int64_t utime() const { return UtimeOf(step_); }
  const Joints& q() const { return arm_.q(); }
  Eigen::Isometry3d X_WC() const;
  bool stopped() const { return stopped_; }
  /// Clouds captured and not yet published (cloud_delay), and whether a
  /// frame is rendering (async_camera): what the node holds in flight.
  std::size_t clouds_in_flight() const { return delayed_.size() + (rendering_.valid() ? 1 : 0); }
  /// The twist executed in the last Advance() (zero when stopped) and what
  /// the arm made of it.
  const Twist& executed_twist() const { return executed_; }
  const JointCommand& last_joints() const { return arm_.command(); }
  /// The simulator's part of the step's record, after Publish(): the step
  /// and time, the camera pose, whether a frame was taken, and the last
  /// frame's cloud sizes and OOI pixels (not the arm: it moves in Advance()).
  void Record(StepRecord* row) const;
  /// The arm (for the run record: StepRecord::arm).
  const SimulatedUr5e& arm() const { return arm_; }
  /// True when the last Publish() took a new camera frame (with
  /// async_camera: collected a finished one).
  bool published_frame() const { return published_frame_; }
  const ObservedFrame& first_frame() const { return first_; }
  const ObservedFrame& last_frame() const { return last_; }
  const SimNodeCounters& counters() const { return counters_; }

 private:
  void OnTwist(const lcm::ReceiveBuffer* buffer, const std::string& channel);
  // A frame as the camera delivers it: what it saw and the cloud message.
  struct Capture {
    ObservedFrame observed;
    labelled_cloud_t message;
    long long step{0};  // the exposure's
  };
  double TimeOf(long long step) const;         // s
  std::int64_t UtimeOf(long long step) const;  // µs, rounded
  Capture Take(const Eigen::Isometry3d& X_WC, long long step, long long frame);
  void Deliver(Capture capture);

  lcm::LCM* bus_;
  lcm::Subscription* subscription_{nullptr};
  SimNodeConfig config_;
  SimulatedUr5e arm_;  // the same arm as the in-process experiment's
  std::unique_ptr<CameraSensor> camera_;  // the same camera and perception as the experiment's
  Joints qdot_{Joints::Zero()};
  long long step_{0};
  Twist executed_{Twist::Zero()};
  bool published_frame_{false};
  CommandWatchdog watchdog_{0};  // command_timeout in whole steps, as µs
  long long delay_steps_{0};    // cloud_delay in steps
  bool stopped_{true};
  ObservedFrame first_, last_;
  SimNodeCounters counters_;
  std::deque<std::pair<long long, labelled_cloud_t>> delayed_;  // (publication step, message)
  std::mt19937 fault_rng_;
  std::future<Capture> rendering_;  // async_camera: the frame being rendered (uses camera_)
};

}  // namespace unveil
