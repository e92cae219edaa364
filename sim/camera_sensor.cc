#include "sim/camera_sensor.h"

#include <opencv2/core.hpp>

#include "lib/loop/step_record.h"
#include "lib/perception/rgbd_to_cloud.h"

namespace unveil {

ObservedFrame PerceiveFrame(RenderedFrame frame, const RedSegmentationParams& segmentation, double min_depth,
                            double max_depth, Points3* ooi, Points3* obstacles) {
  ObservedFrame o;
  o.frame = std::move(frame);
  o.segmentation = SegmentRed(o.frame.bgr, segmentation);
  CloudOptions options;  // the camera already rendered at its stride
  options.min_depth = min_depth;
  options.max_depth = max_depth;
  const auto cloud = RgbdToCloud(o.frame.bgr, o.frame.depth, o.segmentation, o.frame.intrinsics, options);
  ClassifiedPoints points = SplitByLabel(*cloud);
  o.n_ooi = static_cast<int>(points.ooi_C.cols());
  o.n_obstacle = static_cast<int>(points.obstacle_C.cols());
  o.visible_ooi_px = cv::countNonZero(o.frame.ooi_mask);
  o.segmented_ooi_px = cv::countNonZero(o.segmentation);
  *ooi = std::move(points.ooi_C);
  *obstacles = std::move(points.obstacle_C);
  return o;
}

ObservedFrame ObserveScene(RaycastCamera* camera, const Eigen::Isometry3d& X_WC,
                           const RedSegmentationParams& segmentation, double t, Points3* ooi,
                           Points3* obstacles) {
  ObservedFrame o = PerceiveFrame(camera->Render(X_WC), segmentation, camera->params().min_depth,
                                  camera->params().max_depth, ooi, obstacles);
  o.t = t;
  o.X_WC = X_WC;
  return o;
}

double RenderedViewScorer::Score(const Eigen::Isometry3d& X_WC) const {
  return cv::countNonZero(camera_.Render(X_WC).ooi_mask);
}

std::optional<ClassifiedCloud> CameraSensor::Observe(const Eigen::Isometry3d& X_WC, double t) {
  ClassifiedCloud cloud(t, X_WC, Points3(3, 0), Points3(3, 0));
  last_ = ObserveScene(&camera_, X_WC, segmentation_, t, &cloud.ooi_C, &cloud.obstacle_C);
  if (!have_first_) {
    first_ = last_;
    have_first_ = true;
  }
  return cloud;
}

void CameraSensor::Record(StepRecord* record) const {
  record->visible_ooi_px = last_.visible_ooi_px;
  record->segmented_ooi_px = last_.segmented_ooi_px;
}

}  // namespace unveil
