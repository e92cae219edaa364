#include "sim/camera_sensor.h"

#include "lib/common/check.h"

#include <opencv2/core.hpp>

#include "lib/loop/step_record.h"
#include "lib/perception/rgbd_to_cloud.h"

namespace unveil {

CloudOptions CameraCloudOptions(const RaycastCameraParams& camera) {
  CloudOptions options;
  options.min_depth = camera.min_depth;
  options.max_depth = camera.max_depth;
  return options;
}

ObservedFrame PerceiveFrame(RenderedFrame frame, const SegmentationParams& segmentation,
                            const CloudOptions& options, Points3* ooi, Points3* obstacles,
                            const PerceptionFaults* faults, std::uint64_t frame_number) {
  ObservedFrame o;
  o.frame = std::move(frame);
  if (faults != nullptr) {
    AddFlyingPixels(*faults, frame_number, &o.frame.depth);
    AddDepthHoles(*faults, frame_number, o.frame.intrinsics.fx, &o.frame.depth);
  }
  o.segmentation = Segment(o.frame.bgr, segmentation);
  if (faults != nullptr) AddSegmentationErrors(*faults, frame_number, o.frame.depth, &o.segmentation);
  CloudStats stats;
  const auto cloud = RgbdToCloud(o.frame.bgr, o.frame.depth, o.segmentation, o.frame.intrinsics, options, &stats);
  ClassifiedPoints points = SplitByLabel(*cloud, stats.ooi_points);
  o.n_ooi = static_cast<int>(points.ooi_C.cols());
  o.n_obstacle = static_cast<int>(points.obstacle_C.cols());
  o.visible_ooi_px = cv::countNonZero(o.frame.ooi_mask);
  o.segmented_ooi_px = cv::countNonZero(o.segmentation);
  *ooi = std::move(points.ooi_C);
  *obstacles = std::move(points.obstacle_C);
  return o;
}

void ApplyDepthArtefacts(const std::string& model, RaycastCameraParams* camera, PerceptionFaults* faults) {
  UNVEIL_THROW_UNLESS(model == "d435" || model == "none", "--depth-artefacts must be d435 or none, got '" << model << "'");
  if (model != "d435") return;
  *faults = PerceptionFaults::D435Depth(camera->seed);
  camera->depth_noise = PerceptionFaults::D435DepthNoise(camera->intrinsics.fx);
}

ObservedFrame ObserveScene(RaycastCamera* camera, const Eigen::Isometry3d& X_WC,
                           const SegmentationParams& segmentation, double t, Points3* ooi,
                           Points3* obstacles) {
  ObservedFrame o = PerceiveFrame(camera->Render(X_WC), segmentation, CameraCloudOptions(camera->params()), ooi,
                                  obstacles);
  o.t = t;
  o.X_WC = X_WC;
  return o;
}

double RenderedViewScorer::Score(const Eigen::Isometry3d& X_WC) const {
  RenderedFrame frame = camera_.Render(X_WC);
  if (!segmentation_) return cv::countNonZero(frame.ooi_mask);
  cv::Mat mask = Segment(frame.bgr, *segmentation_);
  // (Its own stream of faults: the views are not the camera's frames.)
  PerceptionFaults faults = faults_;
  faults.seed = faults_.seed ^ 0x5EED5EEDULL;
  AddSegmentationErrors(faults, views_++, frame.depth, &mask);
  return cv::countNonZero(mask);
}

std::optional<ClassifiedCloud> CameraSensor::Observe(const Eigen::Isometry3d& X_WC, double t) {
  ClassifiedCloud cloud(t, X_WC, Points3(3, 0), Points3(3, 0));
  last_ = PerceiveFrame(camera_.Render(X_WC), segmentation_, cloud_, &cloud.ooi_C, &cloud.obstacle_C,
                        faults_.any() ? &faults_ : nullptr, frames_++);
  last_.t = t;
  last_.X_WC = X_WC;
  if (unoccluded_) last_.unoccluded_ooi_px = cv::countNonZero(unoccluded_->Render(X_WC).ooi_mask);
  if (!have_first_) {
    first_ = last_;
    have_first_ = true;
  }
  return cloud;
}

void CameraSensor::JudgeUnveiling(double success_ratio) {
  RaycastCameraParams params = camera_.params();
  params.depth_noise = params.color_noise = 0.0;  // (the mask does not depend on them)
  unoccluded_ = std::make_unique<RaycastCamera>(ooi_, params);
  success_ratio_ = success_ratio;
}

void CameraSensor::Record(StepRecord* record) const {
  record->visible_ooi_px = last_.visible_ooi_px;
  record->segmented_ooi_px = last_.segmented_ooi_px;
  if (last_.unoccluded_ooi_px) {
    record->unoccluded_ooi_px = *last_.unoccluded_ooi_px;
    record->unveiled = *last_.unoccluded_ooi_px > 0 &&
                       last_.visible_ooi_px >= success_ratio_ * *last_.unoccluded_ooi_px;
  }
}

}  // namespace unveil
