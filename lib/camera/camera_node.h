#pragma once
/// @file
/// unveil-camera-node: an RGB-D camera's frames as the camera script
/// (scripts/unveil_camera.py, on pyrealsense2, live or from a .bag) writes
/// them to its standard input (lib/perception/rgbd_frame_stream.h), through
/// unveil's perception (a perception file's segmentation and depth
/// cleaning, then the cloud of every stride-th pixel), out on UNVEIL_CLOUD as
/// the simulator's node publishes its clouds: stamped with the colour
/// exposure's time and the camera's pose at that time, with the colour
/// image's size and intrinsics.
///
/// The pose is interpolated between the two robot states (UNVEIL_ROBOT_STATE,
/// the driver's camera pose by the cell's kinematics) that bracket the
/// exposure: position linearly, rotation by slerp. A frame waits up to
/// pose_wait after it was read for a state stamped at or after its exposure,
/// and is dropped, counted with the reason, when none comes, when the states
/// around it are more than max_state_gap apart, or when it is older than the
/// states kept. A camera that does not move (on a stand; a recording played
/// without an arm) has a fixed pose instead. Camera, robot and this node
/// stamp with the host's clock (CLOCK_REALTIME, µs), so the three agree on
/// one machine.

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include <Eigen/Geometry>
#include <lcm/lcm-cpp.hpp>

#include "lib/common/field_table.h"
#include "lib/perception/rgbd_frame_stream.h"
#include "lib/perception/rgbd_to_cloud.h"
#include "lib/perception/segmentation.h"

namespace unveil {

struct CameraNodeConfig {
  SegmentationParams segmentation;
  CloudOptions cloud = [] {  ///< the paper's stride: a 848x480 frame gives a 170x96 cloud (~0.2 MB on LCM)
    CloudOptions c;
    c.stride = kPaperStride;
    return c;
  }();
  /// A camera that does not move: every cloud at this pose; none: the robot states'.
  std::optional<Eigen::Isometry3d> fixed_X_WC;
  double pose_wait{0.02};      ///< s a frame waits for the robot state after its exposure
  double max_state_gap{0.05};  ///< s: farther apart around an exposure, the states do not give its pose
  double state_history{2.0};   ///< s of robot states kept
  /// Throws InputError naming the first invalid field.
  void Validate() const;
};

/// The camera's poses at the robot states, for the poses between them.
class PoseHistory {
 public:
  explicit PoseHistory(std::int64_t span_us) : span_us_(span_us) {}
  /// A state's pose; one not after the newest is ignored (false).
  bool Add(std::int64_t utime, const Eigen::Isometry3d& X_WC);
  /// The pose at `utime` between the two states around it; nullopt with
  /// `why` before the first kept, after the newest, or across a gap wider
  /// than `max_gap_us`.
  std::optional<Eigen::Isometry3d> At(std::int64_t utime, std::int64_t max_gap_us, std::string* why) const;
  std::optional<std::int64_t> newest() const;

 private:
  std::int64_t span_us_;
  std::deque<std::pair<std::int64_t, Eigen::Isometry3d>> states_;
};

/// What the node did with one frame: a row of its log (--log).
struct CameraFrameRecord {
  long long frame{0};             ///< the camera's counter
  std::int64_t utime{0};          ///< the colour exposure's (µs, host clock)
  std::int64_t read_utime{0};     ///< when the node had the whole frame
  std::optional<std::int64_t> published_utime;  ///< when its cloud went out (none: dropped)
  double perception_ms{0.0};      ///< segmentation and cloud
  int ooi_points{0}, obstacle_points{0};
  long long lost{0};              ///< frames missing before this one, by the counter
  std::string dropped;            ///< why it was not published ("" when it was)
};
const FieldTable<CameraFrameRecord>& CameraFrameFields();

struct CameraNodeCounters {
  long long frames{0}, published{0}, dropped{0}, lost{0}, states{0}, bad_states{0};
};

/// The host's clock (CLOCK_REALTIME) in µs.
std::int64_t HostUtime();

class CameraNode {
 public:
  /// `now_us`: the host's clock (a test's own).
  CameraNode(lcm::LCM* bus, const CameraNodeConfig& config, std::function<std::int64_t()> now_us = HostUtime);
  ~CameraNode();  ///< unsubscribes: the bus may outlive the node
  CameraNode(const CameraNode&) = delete;
  CameraNode& operator=(const CameraNode&) = delete;

  /// The frame through perception, published with its pose, or dropped
  /// with the reason.
  CameraFrameRecord Handle(const StampedRgbdFrame& frame);

  const CameraNodeCounters& counters() const { return counters_; }
  const std::string& last_error() const { return last_error_; }

 private:
  void OnRobotState(const lcm::ReceiveBuffer* buffer, const std::string& channel);
  std::optional<Eigen::Isometry3d> PoseAt(std::int64_t utime, std::int64_t read_utime, std::string* why);

  lcm::LCM* bus_;
  lcm::Subscription* subscription_{nullptr};
  CameraNodeConfig config_;
  std::function<std::int64_t()> now_us_;
  PoseHistory history_;
  std::optional<long long> last_frame_;
  CameraNodeCounters counters_;
  std::string last_error_;
};

/// The node's process: frames from `frames` until they end, each handled and,
/// when `log` is given, logged; `each_second` once per second of the frames'
/// clock. Returns the frames read.
long long RunCameraNode(RgbdFrameStreamReader* frames, CameraNode* node, CsvTableWriter<CameraFrameRecord>* log,
                        const std::function<void()>& each_second = {});

}  // namespace unveil
