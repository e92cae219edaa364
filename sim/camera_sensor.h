#pragma once
/// @file
/// The sensor of the simulated experiment: the ray-cast RGB-D camera, the
/// red segmentation and the labelled cloud, as a real camera's pipeline
/// would give it (lib/perception), behind the sensor interface.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "lib/controller/view_scorer.h"
#include "lib/loop/sensor.h"
#include "lib/perception/segmentation.h"
#include "lib/perception/rgbd_to_cloud.h"
#include "sim/perception_faults.h"
#include "sim/raycast_camera.h"

namespace unveil {

/// The simulated camera's segmentation (data/params/red_segmentation_sim.yaml
/// holds the same): the camera renders every stride-th pixel, where the 8 mm
/// stalk is ~2 pixels wide, so no opening (it would erase it) and blobs of 2
/// pixels are kept.
inline SegmentationParams SimulatedCameraSegmentation() { return SegmentationParams::Hsv(8, 172, 120, 50, 1, 3, 2); }

/// `--depth-artefacts MODEL`: "none", or "d435", a RealSense D435's depth
/// (sim/perception_faults.h: flying pixels, the stereo shadow, dropouts, and
/// its noise in `camera`'s renders; the segmentation stays exact). Throws
/// InputError naming the flag for another word.
void ApplyDepthArtefacts(const std::string& model, RaycastCameraParams* camera, PerceptionFaults* faults);

/// A camera frame with what the perception made of it.
struct ObservedFrame {
  double t{0.0};
  Eigen::Isometry3d X_WC{Eigen::Isometry3d::Identity()};  ///< where it was taken
  RenderedFrame frame;
  cv::Mat segmentation;  ///< CV_8UC1 mask
  int n_ooi{0}, n_obstacle{0};
  int visible_ooi_px{0};    ///< ground truth: OOI pixels in the image
  int segmented_ooi_px{0};  ///< OOI pixels the segmentation found
  /// Ground truth, when the sensor judges the unveiling (JudgeUnveiling()):
  /// the OOI pixels of the same view with everything but the OOI removed.
  std::optional<int> unoccluded_ooi_px;
};

/// Segments a rendered frame and converts it to the two point sets (camera
/// frame) of the servo task with `cloud`'s options (its stride 1: the camera
/// already rendered at its own): the perception half of ObserveScene().
/// With `faults`, frame number `frame_number`'s flying pixels and holes go
/// into the depth before the segmentation, and its segmentation errors into
/// the mask after it.
ObservedFrame PerceiveFrame(RenderedFrame frame, const SegmentationParams& segmentation,
                            const CloudOptions& cloud, Points3* ooi, Points3* obstacles,
                            const PerceptionFaults* faults = nullptr, std::uint64_t frame_number = 0);

/// The cloud options of `camera`'s frames: its depth range.
CloudOptions CameraCloudOptions(const RaycastCameraParams& camera);

/// Renders the view from X_WC and perceives it (PerceiveFrame()).
ObservedFrame ObserveScene(RaycastCamera* camera, const Eigen::Isometry3d& X_WC,
                           const SegmentationParams& segmentation, double t, Points3* ooi,
                           Points3* obstacles);

/// Views scored by rendering the scene: the OOI pixels of the ground-truth
/// mask (nbv's oracle), or, given a segmentation, the OOI pixels it finds
/// in the rendered image, with `faults`' segmentation errors (mts: a real
/// camera array segments its images, through the same imperfect
/// perception as the camera's).
class RenderedViewScorer final : public ViewScorer {
 public:
  RenderedViewScorer(const SceneGeometry& geometry, const RaycastCameraParams& camera)
      : camera_(geometry, camera) {}
  RenderedViewScorer(const SceneGeometry& geometry, const RaycastCameraParams& camera,
                     const SegmentationParams& segmentation, const PerceptionFaults& faults)
      : camera_(geometry, camera), segmentation_(segmentation), faults_(faults) {}
  double Score(const Eigen::Isometry3d& X_WC) const override;

 private:
  mutable RaycastCamera camera_;  // (Render() counts frames)
  std::optional<SegmentationParams> segmentation_;
  PerceptionFaults faults_;
  mutable std::uint64_t views_{0};  // the faults' frame number
};

class CameraSensor final : public Sensor {
 public:
  /// `cleaning`: the cloud's depth cleaning (off by default).
  CameraSensor(const SceneGeometry& geometry, const RaycastCameraParams& camera,
               const SegmentationParams& segmentation, const PerceptionFaults& faults = {},
               const DepthCleaning& cleaning = {})
      : camera_(geometry, camera), ooi_(OoiPart(geometry)), segmentation_(segmentation), faults_(faults),
        cloud_(CameraCloudOptions(camera)) {
    faults_.Validate();
    cloud_.cleaning = cleaning;
    cloud_.Validate();
  }
  std::optional<ClassifiedCloud> Observe(const Eigen::Isometry3d& X_WC, double t) override;
  /// From now on each frame is also rendered with the OOI alone: the OOI is
  /// unveiled when the pixels seen are at least `success_ratio` of those
  /// (and there are some).
  void JudgeUnveiling(double success_ratio);
  /// visible_ooi_px and segmented_ooi_px of the last frame, and with
  /// JudgeUnveiling(), unoccluded_ooi_px and unveiled.
  void Record(StepRecord* record) const override;
  const ObservedFrame& first() const { return first_; }
  const ObservedFrame& last() const { return last_; }

 private:
  RaycastCamera camera_;
  SceneGeometry ooi_;                           // the OOI alone
  std::unique_ptr<RaycastCamera> unoccluded_;   // their camera, with JudgeUnveiling()
  double success_ratio_{1.0};
  SegmentationParams segmentation_;
  PerceptionFaults faults_;
  CloudOptions cloud_;
  std::uint64_t frames_{0};
  ObservedFrame first_, last_;
  bool have_first_{false};
};

}  // namespace unveil
