#include "lib/servo/lcm_cloud_sensor.h"

namespace unveil {

bool LcmCloudSensor::Receive(const lcm::ReceiveBuffer& buffer, std::string* why) {
  labelled_cloud_t message;
  if (message.decode(buffer.data, 0, static_cast<int>(buffer.data_size)) < 0) {
    *why = "does not decode as labelled_cloud_t (wrong type or truncated)";
    return false;
  }
  std::optional<StampedCloud> cloud = FromCloudMessage(message, why);
  if (!cloud) return false;
  last_ = std::move(cloud);
  return true;
}

std::optional<ClassifiedCloud> LcmCloudSensor::Observe(const Eigen::Isometry3d& X_WC, double t) {
  ClassifiedCloud cloud;
  cloud.t = t;
  cloud.X_WC = X_WC;
  if (!last_) return cloud;
  cloud.t = static_cast<double>(last_->utime) * 1e-6;
  cloud.X_WC = last_->X_WC;
  cloud.ooi_C = last_->points.ooi_C;
  cloud.obstacle_C = last_->points.obstacle_C;
  return cloud;
}

}  // namespace unveil
