#include "lib/servo/lcm_cloud_sensor.h"

#include <utility>

namespace unveil {

bool LcmCloudSensor::Receive(const lcm::ReceiveBuffer& buffer, std::string* why) {
  labelled_cloud_t message;
  if (!DecodeMessage(buffer.data, buffer.data_size, &message, why)) return false;
  std::optional<StampedCloud> cloud = FromCloudMessage(message, why);
  if (!cloud) return false;
  last_ = std::move(cloud);
  return true;
}

std::optional<ClassifiedCloud> LcmCloudSensor::Take() {
  if (!last_) return std::nullopt;
  ClassifiedCloud cloud(static_cast<double>(last_->utime) * 1e-6, last_->X_WC, std::move(last_->points.ooi_C),
                        std::move(last_->points.obstacle_C));
  last_.reset();
  return cloud;
}

}  // namespace unveil
