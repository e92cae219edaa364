#include "lib/lcm/translators.h"

#include "lib/lcm/twist_translator.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <limits>

namespace unveil {

// The message's REASON_* constants are TaskStatus's values.
static_assert(static_cast<int>(TaskStatus::kOk) == servo_status_t::REASON_OK);
static_assert(static_cast<int>(TaskStatus::kNoRoi) == servo_status_t::REASON_NO_ROI);
static_assert(static_cast<int>(TaskStatus::kInvalidRoi) == servo_status_t::REASON_INVALID_ROI);
static_assert(static_cast<int>(TaskStatus::kNoCloud) == servo_status_t::REASON_NO_CLOUD);
static_assert(static_cast<int>(TaskStatus::kInvalidCloud) == servo_status_t::REASON_INVALID_CLOUD);
static_assert(static_cast<int>(ServoState::kStopped) == servo_status_t::STATE_STOPPED);

namespace {

void PoseToMessage(const Eigen::Isometry3d& X, double p[3], double q[4]) {
  const Eigen::Quaterniond r(X.linear());
  for (int i = 0; i < 3; ++i) p[i] = X.translation()[i];
  q[0] = r.w();
  q[1] = r.x();
  q[2] = r.y();
  q[3] = r.z();
}

// A pose from a message: finite, and a quaternion of unit norm (±1e-6).
bool PoseFromMessage(const double p[3], const double q[4], Eigen::Isometry3d* X, std::string* why) {
  const Eigen::Vector3d t(p[0], p[1], p[2]);
  const Eigen::Quaterniond r(q[0], q[1], q[2], q[3]);
  if (!t.allFinite() || !r.coeffs().allFinite()) {
    if (why) *why = "camera pose is not finite";
    return false;
  }
  if (std::abs(r.norm() - 1.0) > 1e-6) {
    if (why) *why = "camera orientation is not a unit quaternion (norm " + std::to_string(r.norm()) + ")";
    return false;
  }
  *X = Eigen::Isometry3d::Identity();
  X->linear() = r.normalized().toRotationMatrix();
  X->translation() = t;
  return true;
}

bool Finite(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// A big-endian int32 at `offset` of `bytes` (LCM's encoding), if there.
std::optional<std::int32_t> Int32At(const unsigned char* bytes, std::size_t size, std::size_t offset) {
  if (offset + 4 > size) return std::nullopt;
  const std::uint32_t u = (std::uint32_t{bytes[offset]} << 24) | (std::uint32_t{bytes[offset + 1]} << 16) |
                          (std::uint32_t{bytes[offset + 2]} << 8) | std::uint32_t{bytes[offset + 3]};
  return static_cast<std::int32_t>(u);
}

// The counts a message's bytes declare, checked against the bytes, before
// the generated decoder trusts them.
bool CountsFit(const labelled_cloud_t&, const unsigned char* bytes, std::size_t size, std::string* why) {
  // hash, utime, frame, p_WC[3], q_WC[4], fx, fy, cx, cy, width, height: 120
  // bytes, then num_points, then 4 + 4 + 4 + 1 bytes a point.
  constexpr std::size_t kCountOffset = 120, kHeader = kCountOffset + 4, kPerPoint = 13;
  const std::optional<std::int32_t> n = Int32At(bytes, size, kCountOffset);
  if (!n) return true;  // too short: the decoder says so
  if (*n < 0 || size != kHeader + kPerPoint * static_cast<std::size_t>(*n)) {
    *why = "labelled_cloud_t: num_points " + std::to_string(*n) + " does not match the message's " +
           std::to_string(size) + " bytes";
    return false;
  }
  return true;
}
bool CountsFit(const servo_params_t&, const unsigned char* bytes, std::size_t size, std::string* why) {
  std::size_t offset = 16;  // hash, utime
  for (const char* field : {"controller", "parameters_json"}) {
    const std::optional<std::int32_t> length = Int32At(bytes, size, offset);  // with its '\0'
    if (!length) return true;
    offset += 4;
    if (*length < 1 || static_cast<std::size_t>(*length) > size - offset ||
        bytes[offset + static_cast<std::size_t>(*length) - 1] != 0) {
      *why = std::string("servo_params_t: ") + field + " has length " + std::to_string(*length) +
             ", not a terminated string within the message's " + std::to_string(size) + " bytes";
      return false;
    }
    offset += static_cast<std::size_t>(*length);
  }
  return true;
}
// Fixed-size messages: the decoder reads exactly their size.
template <typename Message>
bool CountsFit(const Message&, const unsigned char*, std::size_t, std::string*) {
  return true;
}

}  // namespace

template <typename Message>
bool DecodeMessage(const void* data, std::size_t size, Message* message, std::string* why) {
  std::string reason;
  const auto* bytes = static_cast<const unsigned char*>(data);
  const bool decoded = size <= static_cast<std::size_t>(std::numeric_limits<int>::max()) &&
                       CountsFit(*message, bytes, size, &reason) &&
                       message->decode(data, 0, static_cast<int>(size)) == static_cast<int>(size);
  if (!decoded && why) {
    *why = !reason.empty() ? reason
                           : std::string("does not decode as ") + Message::getTypeName() + " (wrong type, " +
                                 std::to_string(size) + " bytes: truncated or with bytes left over)";
  }
  return decoded;
}
template bool DecodeMessage(const void*, std::size_t, labelled_cloud_t*, std::string*);
template bool DecodeMessage(const void*, std::size_t, robot_state_t*, std::string*);
template bool DecodeMessage(const void*, std::size_t, robot_status_t*, std::string*);
template bool DecodeMessage(const void*, std::size_t, servo_params_t*, std::string*);
template bool DecodeMessage(const void*, std::size_t, servo_status_t*, std::string*);
template bool DecodeMessage(const void*, std::size_t, twist_t*, std::string*);

TwistVerdict ReceiveTwist(const void* data, std::size_t size, std::int64_t now_us, CommandWatchdog* watchdog,
                          std::string* why) {
  twist_t message;
  if (!DecodeMessage(data, size, &message, why)) return TwistVerdict::kInvalid;
  return watchdog->Offer(FromTwistMessage(message), message.utime, now_us, why);
}

labelled_cloud_t ToCloudMessage(const StampedCloud& c) {
  labelled_cloud_t m;
  m.utime = c.utime;
  m.frame = c.frame;
  PoseToMessage(c.X_WC, m.p_WC, m.q_WC);
  m.fx = c.intrinsics.fx;
  m.fy = c.intrinsics.fy;
  m.cx = c.intrinsics.cx;
  m.cy = c.intrinsics.cy;
  m.width = c.width;
  m.height = c.height;
  const Eigen::Index n_ooi = c.points.ooi_C.cols(), n = n_ooi + c.points.obstacle_C.cols();
  m.num_points = static_cast<std::int32_t>(n);
  m.x.resize(static_cast<std::size_t>(n));
  m.y.resize(static_cast<std::size_t>(n));
  m.z.resize(static_cast<std::size_t>(n));
  m.label.resize(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const bool ooi = i < n_ooi;
    const Eigen::Vector3d p = ooi ? c.points.ooi_C.col(i) : c.points.obstacle_C.col(i - n_ooi);
    const std::size_t k = static_cast<std::size_t>(i);
    m.x[k] = static_cast<float>(p.x());
    m.y[k] = static_cast<float>(p.y());
    m.z[k] = static_cast<float>(p.z());
    m.label[k] = ooi ? labelled_cloud_t::LABEL_OOI : labelled_cloud_t::LABEL_OTHER;
  }
  return m;
}

std::optional<StampedCloud> FromCloudMessage(const labelled_cloud_t& m, std::string* why) {
  StampedCloud c;
  c.utime = m.utime;
  c.frame = m.frame;
  if (!PoseFromMessage(m.p_WC, m.q_WC, &c.X_WC, why)) return std::nullopt;
  if (!Finite({m.fx, m.fy, m.cx, m.cy}) || !(m.fx > 0) || !(m.fy > 0)) {
    if (why) *why = "intrinsics are not finite and positive";
    return std::nullopt;
  }
  c.intrinsics = CameraIntrinsics{m.fx, m.fy, m.cx, m.cy, 0.001};
  c.width = m.width;
  c.height = m.height;
  const std::size_t n = m.num_points < 0 ? 0 : static_cast<std::size_t>(m.num_points);
  if (m.num_points < 0 || m.x.size() != n || m.y.size() != n || m.z.size() != n || m.label.size() != n) {
    if (why) *why = "num_points " + std::to_string(m.num_points) + " does not match the arrays' sizes";
    return std::nullopt;
  }
  Eigen::Index n_ooi = 0;
  for (std::int32_t i = 0; i < m.num_points; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (!std::isfinite(m.x[k]) || !std::isfinite(m.y[k]) || !std::isfinite(m.z[k])) {
      if (why) *why = "point " + std::to_string(i) + " is not finite";
      return std::nullopt;
    }
    n_ooi += m.label[k] == labelled_cloud_t::LABEL_OOI ? 1 : 0;
  }
  c.points.ooi_C.resize(3, n_ooi);
  c.points.obstacle_C.resize(3, m.num_points - n_ooi);
  Eigen::Index i_ooi = 0, i_other = 0;
  for (std::int32_t i = 0; i < m.num_points; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Eigen::Vector3d p(m.x[k], m.y[k], m.z[k]);
    if (m.label[k] == labelled_cloud_t::LABEL_OOI) {
      c.points.ooi_C.col(i_ooi++) = p;
    } else {
      c.points.obstacle_C.col(i_other++) = p;
    }
  }
  return c;
}

robot_state_t ToRobotStateMessage(const RobotState& s) {
  robot_state_t m;
  m.utime = s.utime;
  for (int i = 0; i < 6; ++i) {
    m.q[i] = s.q[i];
    m.qdot[i] = s.qdot[i];
  }
  PoseToMessage(s.X_WC, m.p_WC, m.q_WC);
  m.stopped = s.stopped ? 1 : 0;
  return m;
}

std::optional<RobotState> FromRobotStateMessage(const robot_state_t& m, std::string* why) {
  RobotState s;
  s.utime = m.utime;
  for (int i = 0; i < 6; ++i) {
    s.q[i] = m.q[i];
    s.qdot[i] = m.qdot[i];
  }
  if (!s.q.allFinite() || !s.qdot.allFinite()) {
    if (why) *why = "joint positions or velocities are not finite";
    return std::nullopt;
  }
  if (!PoseFromMessage(m.p_WC, m.q_WC, &s.X_WC, why)) return std::nullopt;
  s.stopped = m.stopped != 0;
  return s;
}

ServoStatus MakeServoStatus(const ServoController& controller, double dist_roi, bool settled, bool ever_ok,
                            std::int64_t utime, std::int64_t quiet_since_utime) {
  const UnveilDiagnostics& d = controller.diagnostics();
  ServoStatus s;
  s.utime = utime;
  if (d.status != TaskStatus::kOk) {
    s.state = ever_ok ? ServoState::kStopped : ServoState::kWaiting;
  } else if (settled) {
    s.state = ServoState::kSettled;
  } else if (d.active_pairs > 0) {
    s.state = ServoState::kUnveiling;
  } else {
    s.state = ServoState::kReaching;
  }
  s.diagnostics = d;
  s.dist_roi = dist_roi;
  s.v_c1_norm = controller.v_c1().norm();
  s.v_c2_norm = controller.v_c2().norm();
  s.twist_norm = controller.twist().norm();
  s.quiet_since_utime = quiet_since_utime;
  return s;
}

servo_status_t ToStatusMessage(const ServoStatus& s) {
  const UnveilDiagnostics& d = s.diagnostics;
  servo_status_t m;
  m.utime = s.utime;
  m.state = static_cast<std::int8_t>(s.state);
  m.reason = static_cast<std::int8_t>(d.status);
  m.n = d.n;
  m.m = d.m;
  m.active_pairs = d.active_pairs;
  m.has_min_r_hat = std::isfinite(d.min_r_hat) ? 1 : 0;
  m.min_r_hat = std::isfinite(d.min_r_hat) ? d.min_r_hat : 0.0;
  m.theta = d.theta;
  m.f = d.f;
  m.dist_roi = s.dist_roi;
  m.v_c1_norm = s.v_c1_norm;
  m.v_c2_norm = s.v_c2_norm;
  m.twist_norm = s.twist_norm;
  m.cloud_age = d.cloud_age;
  m.quiet_since_utime = s.quiet_since_utime;
  return m;
}

std::optional<ServoStatus> FromStatusMessage(const servo_status_t& m, std::string* why) {
  if (!Finite({m.min_r_hat, m.theta, m.f, m.dist_roi, m.v_c1_norm, m.v_c2_norm, m.twist_norm, m.cloud_age})) {
    if (why) *why = "a status field is not finite";
    return std::nullopt;
  }
  if (m.state < servo_status_t::STATE_WAITING || m.state > servo_status_t::STATE_STOPPED ||
      m.reason < servo_status_t::REASON_OK || m.reason > servo_status_t::REASON_INVALID_CLOUD) {
    if (why) *why = "state or reason out of range";
    return std::nullopt;
  }
  ServoStatus s;
  UnveilDiagnostics& d = s.diagnostics;
  s.utime = m.utime;
  s.state = static_cast<ServoState>(m.state);
  d.status = static_cast<TaskStatus>(m.reason);
  d.n = m.n;
  d.m = m.m;
  d.active_pairs = m.active_pairs;
  d.min_r_hat = m.has_min_r_hat ? m.min_r_hat : std::numeric_limits<double>::infinity();
  d.theta = m.theta;
  d.f = m.f;
  d.cloud_age = m.cloud_age;
  s.dist_roi = m.dist_roi;
  s.v_c1_norm = m.v_c1_norm;
  s.v_c2_norm = m.v_c2_norm;
  s.twist_norm = m.twist_norm;
  s.quiet_since_utime = m.quiet_since_utime;
  return s;
}

servo_params_t ToParamsMessage(const ServoParams& p) {
  servo_params_t m;
  m.utime = p.utime;
  m.controller = p.controller;
  m.parameters_json = p.parameters_json;
  return m;
}

std::optional<ServoParams> FromParamsMessage(const servo_params_t& m, std::string* why) {
  const nlohmann::json parsed = nlohmann::json::parse(m.parameters_json, nullptr, /*allow_exceptions=*/false);
  if (!parsed.is_object()) {
    if (why) *why = "parameters_json is not a JSON object";
    return std::nullopt;
  }
  ServoParams p;
  p.utime = m.utime;
  p.controller = m.controller;
  p.parameters_json = m.parameters_json;
  return p;
}

}  // namespace unveil
