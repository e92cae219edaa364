#include "lib/camera/camera_node.h"

#include <chrono>
#include <climits>
#include <cmath>

#include "lib/common/check.h"
#include "lib/common/ticks.h"
#include "lib/lcm/channels.h"
#include "lib/lcm/translators.h"
#include "lib/perception/labelled_cloud.h"

namespace unveil {

void CameraNodeConfig::Validate() const {
  cloud.Validate();
  UNVEIL_THROW_UNLESS(std::isfinite(pose_wait) && pose_wait >= 0.0 && pose_wait <= 1.0,
                      "--pose-wait must be in [0, 1] s, got " << pose_wait);
  UNVEIL_THROW_UNLESS(std::isfinite(max_state_gap) && max_state_gap > 0.0 && max_state_gap <= 1.0,
                      "the largest gap between robot states must be in (0, 1] s, got " << max_state_gap);
  UNVEIL_THROW_UNLESS(std::isfinite(state_history) && state_history > 0.0 && state_history <= 60.0,
                      "the robot states kept must span (0, 60] s, got " << state_history);
}

std::int64_t HostUtime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

bool PoseHistory::Add(std::int64_t utime, const Eigen::Isometry3d& X_WC) {
  if (!states_.empty() && utime <= states_.back().first) return false;
  states_.emplace_back(utime, X_WC);
  while (states_.size() > 2 && SaturatingDifference(states_.back().first, states_[1].first) >= span_us_) {
    states_.pop_front();
  }
  return true;
}

std::optional<std::int64_t> PoseHistory::newest() const {
  if (states_.empty()) return std::nullopt;
  return states_.back().first;
}

std::optional<Eigen::Isometry3d> PoseHistory::At(std::int64_t utime, std::int64_t max_gap_us, std::string* why) const {
  if (states_.empty() || utime < states_.front().first || utime > states_.back().first) {
    *why = states_.empty() ? "no robot state" : utime < states_.front().first
                                                    ? "older than the robot states kept"
                                                    : "no robot state at or after its exposure";
    return std::nullopt;
  }
  // The first state at or after utime, and the one before it.
  std::size_t b = 0;
  while (states_[b].first < utime) ++b;
  if (states_[b].first == utime) return states_[b].second;
  const auto& [t_a, X_a] = states_[b - 1];
  const auto& [t_b, X_b] = states_[b];
  const std::int64_t gap_us = SaturatingDifference(t_b, t_a);
  if (gap_us > max_gap_us) {
    *why = "the robot states around its exposure are " + std::to_string(static_cast<double>(gap_us) * 1e-3) +
           " ms apart";
    return std::nullopt;
  }
  const double s = static_cast<double>(utime - t_a) / static_cast<double>(gap_us);  // both within max_gap_us
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = (1.0 - s) * X_a.translation() + s * X_b.translation();
  X.linear() = Eigen::Quaterniond(X_a.linear()).slerp(s, Eigen::Quaterniond(X_b.linear())).toRotationMatrix();
  return X;
}

namespace {

FieldTable<CameraFrameRecord> MakeFields() {
  using R = CameraFrameRecord;
  FieldTable<R> t;
  t.push_back({"frame", "", 0, [](const R& r) -> FieldValue { return r.frame; }});
  t.push_back({"utime", "us", 0, [](const R& r) -> FieldValue { return static_cast<long long>(r.utime); }});
  t.push_back({"read_utime", "us", 0, [](const R& r) -> FieldValue { return static_cast<long long>(r.read_utime); }});
  t.push_back({"published_utime", "us", 0, [](const R& r) -> FieldValue {
                 if (!r.published_utime) return kMissing;
                 return static_cast<long long>(*r.published_utime);
               }});
  t.push_back({"latency", "ms", 4, [](const R& r) -> FieldValue {
                 if (!r.published_utime) return kMissing;
                 return static_cast<double>(SaturatingDifference(*r.published_utime, r.utime)) * 1e-3;
               }});
  t.push_back({"perception", "ms", 4, [](const R& r) -> FieldValue { return r.perception_ms; }});
  t.push_back({"ooi_points", "", 0, [](const R& r) -> FieldValue { return static_cast<long long>(r.ooi_points); }});
  t.push_back({"obstacle_points", "", 0,
               [](const R& r) -> FieldValue { return static_cast<long long>(r.obstacle_points); }});
  t.push_back({"lost", "", 0, [](const R& r) -> FieldValue { return r.lost; }});
  t.push_back({"dropped", "", 0, [](const R& r) -> FieldValue { return r.dropped; }});
  return t;
}

}  // namespace

const FieldTable<CameraFrameRecord>& CameraFrameFields() {
  static const FieldTable<CameraFrameRecord> table = MakeFields();
  return table;
}

namespace {
// The span of robot states kept, once the settings are checked.
std::int64_t HistorySpanUs(const CameraNodeConfig& config) {
  config.Validate();
  return std::llround(config.state_history * 1e6);
}
}  // namespace

CameraNode::CameraNode(lcm::LCM* bus, const CameraNodeConfig& config, std::function<std::int64_t()> now_us)
    : bus_(bus), config_(config), now_us_(std::move(now_us)), history_(HistorySpanUs(config)) {
  // The first segmentation and cloud build their tables and thread pools
  // (200 ms measured here): done before the first frame is due, not on it.
  const cv::Mat bgr(48, 64, CV_8UC3, cv::Scalar(0, 0, 200)), depth(48, 64, CV_16UC1, cv::Scalar(500));
  RgbdToCloud(bgr, depth, Segment(bgr, config_.segmentation), CameraIntrinsics{50.0, 50.0, 32.0, 24.0, 0.001},
              config_.cloud);
  if (!config_.fixed_X_WC) subscription_ = bus_->subscribe(kRobotStateChannel, &CameraNode::OnRobotState, this);
}

CameraNode::~CameraNode() {
  if (subscription_) bus_->unsubscribe(subscription_);
}

void CameraNode::OnRobotState(const lcm::ReceiveBuffer* buffer, const std::string&) {
  robot_state_t message;
  std::string why;
  const bool decoded = DecodeMessage(buffer->data, buffer->data_size, &message, &why);
  const std::optional<RobotState> state = decoded ? FromRobotStateMessage(message, &why) : std::nullopt;
  if (!state) {
    ++counters_.bad_states;
    last_error_ = std::string(kRobotStateChannel) + ": " + why;
    return;
  }
  ++counters_.states;
  history_.Add(state->utime, state->X_WC);
}

std::optional<Eigen::Isometry3d> CameraNode::PoseAt(std::int64_t utime, std::int64_t read_utime, std::string* why) {
  if (config_.fixed_X_WC) return config_.fixed_X_WC;
  while (bus_->handleTimeout(0) > 0) {
  }
  const std::int64_t deadline = read_utime + std::llround(config_.pose_wait * 1e6);
  for (;;) {
    const std::optional<std::int64_t> newest = history_.newest();
    if (newest && *newest >= utime) break;
    const std::int64_t left_us = SaturatingDifference(deadline, now_us_());
    if (left_us <= 0) break;
    bus_->handleTimeout(static_cast<int>(std::max<std::int64_t>(1, (left_us + 999) / 1000)));
  }
  return history_.At(utime, std::llround(config_.max_state_gap * 1e6), why);
}

CameraFrameRecord CameraNode::Handle(const StampedRgbdFrame& frame) {
  CameraFrameRecord record;
  record.frame = frame.number;
  record.utime = frame.utime;
  record.read_utime = now_us_();
  ++counters_.frames;
  if (last_frame_ && frame.number > *last_frame_) {
    record.lost = SaturatingDifference(frame.number, *last_frame_) - 1;
  }
  counters_.lost = record.lost > LLONG_MAX - counters_.lost ? LLONG_MAX : counters_.lost + record.lost;
  last_frame_ = frame.number;

  const auto start = std::chrono::steady_clock::now();
  const cv::Mat mask = Segment(frame.frame.bgr, config_.segmentation);
  CloudStats stats;
  const LabelledCloudPtr cloud =
      RgbdToCloud(frame.frame.bgr, frame.frame.depth, mask, frame.frame.intrinsics, config_.cloud, &stats);
  StampedCloud stamped;
  stamped.points = SplitByLabel(*cloud, stats.ooi_points);
  record.perception_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  record.ooi_points = static_cast<int>(stamped.points.ooi_C.cols());
  record.obstacle_points = static_cast<int>(stamped.points.obstacle_C.cols());

  std::string why;
  const std::optional<Eigen::Isometry3d> X_WC = PoseAt(frame.utime, record.read_utime, &why);
  if (!X_WC) {
    ++counters_.dropped;
    record.dropped = "no pose: " + why;
    return record;
  }
  stamped.utime = frame.utime;
  stamped.frame = frame.number;
  stamped.X_WC = *X_WC;
  stamped.intrinsics = frame.frame.intrinsics;
  stamped.width = frame.frame.bgr.cols;
  stamped.height = frame.frame.bgr.rows;
  const labelled_cloud_t message = ToCloudMessage(stamped);
  bus_->publish(kCloudChannel, &message);
  record.published_utime = now_us_();
  ++counters_.published;
  return record;
}

long long RunCameraNode(RgbdFrameStreamReader* frames, CameraNode* node, CsvTableWriter<CameraFrameRecord>* log,
                        const std::function<void()>& each_second) {
  OncePerSecond second;
  while (const std::optional<StampedRgbdFrame> frame = frames->Next()) {
    const CameraFrameRecord record = node->Handle(*frame);
    if (log) log->Write(record);
    if (second.Due(frame->utime) && each_second) each_second();
  }
  return frames->frames_read();
}

}  // namespace unveil
