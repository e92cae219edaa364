#pragma once
/// @file
/// The sensor of the simulated experiment: the ray-cast RGB-D camera, the
/// red segmentation and the labelled cloud, as a real camera's pipeline
/// would give it (lib/perception), behind the sensor interface.

#include <memory>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "lib/controller/view_scorer.h"
#include "lib/loop/sensor.h"
#include "lib/perception/red_segmenter.h"
#include "sim/primitive.h"
#include "sim/raycast_camera.h"

namespace unveil {

/// A camera frame with what the perception made of it.
struct ObservedFrame {
  double t{0.0};
  Eigen::Isometry3d X_WC{Eigen::Isometry3d::Identity()};  ///< where it was taken
  RenderedFrame frame;
  cv::Mat segmentation;  ///< CV_8UC1 mask
  int n_ooi{0}, n_obstacle{0};
  int visible_ooi_px{0};    ///< ground truth: OOI pixels in the image
  int segmented_ooi_px{0};  ///< OOI pixels the segmentation found
};

/// Segments a rendered frame and converts it to the two point sets (camera
/// frame) of the servo task, keeping points with depth in [min_depth,
/// max_depth]: the perception half of ObserveScene().
ObservedFrame PerceiveFrame(RenderedFrame frame, const RedSegmentationParams& segmentation, double min_depth,
                            double max_depth, Points3* ooi, Points3* obstacles);

/// Renders the view from X_WC and perceives it (PerceiveFrame()).
ObservedFrame ObserveScene(RaycastCamera* camera, const Eigen::Isometry3d& X_WC,
                           const RedSegmentationParams& segmentation, double t, Points3* ooi,
                           Points3* obstacles);

/// The views of the `mts` baseline scored by rendering the scene: the OOI
/// pixels of the ground-truth mask (a real camera array would segment its
/// images; here the segmentation's errors are left out of the baseline).
class RenderedViewScorer final : public ViewScorer {
 public:
  RenderedViewScorer(const std::vector<Primitive>& primitives, const RaycastCameraParams& camera)
      : camera_(primitives, camera) {}
  double Score(const Eigen::Isometry3d& X_WC) const override;

 private:
  mutable RaycastCamera camera_;  // (Render() counts frames)
};

class CameraSensor final : public Sensor {
 public:
  CameraSensor(const std::vector<Primitive>& primitives, const RaycastCameraParams& camera,
               const RedSegmentationParams& segmentation)
      : camera_(primitives, camera), segmentation_(segmentation) {}
  std::optional<ClassifiedCloud> Observe(const Eigen::Isometry3d& X_WC, double t) override;
  /// visible_ooi_px and segmented_ooi_px of the last frame.
  void Record(StepRecord* record) const override;
  const ObservedFrame& first() const { return first_; }
  const ObservedFrame& last() const { return last_; }

 private:
  RaycastCamera camera_;
  RedSegmentationParams segmentation_;
  ObservedFrame first_, last_;
  bool have_first_{false};
};

}  // namespace unveil
