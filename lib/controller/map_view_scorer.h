#pragma once
/// @file
/// What a camera pose would reveal, scored on the robot's own voxel map
/// (lib/safety/voxel_map.h) rather than on a rendering of the scene: nbv's
/// score without an oracle, after the ROI-targeted information gain of the
/// ROI viewpoint planner (Zaenker et al., ICRA 2021). Rays are cast from the
/// pose toward the gain region, a sphere, on a grid of `rays` x `rays`
/// directions over the cone the sphere subtends (their spacing follows the
/// region, not the image); a ray outside the camera's frustum is not cast.
/// Each walks the map's voxels from the camera centre until the first
/// occupied one, or until it leaves the region. A view's gain counts, each
/// voxel once:
///   - unknown: the unknown voxels inside the region that its rays cross
///     before anything occupied (optimistic: an unknown voxel does not
///     block the ray), what the view would observe for the first time;
///   - ooi: the occupied OOI voxels inside the region its rays reach first,
///     what it would see of the OOI.
/// The score is unknown + ooi_weight·ooi (in voxels), so that a view is
/// worth what it shows of the OOI plus what it would find out around it. A pose
/// inside the region, or a pose or region centre off the map, scores 0.

#include <Eigen/Geometry>

#include "lib/controller/view_scorer.h"
#include "lib/safety/voxel_map.h"

namespace unveil {

struct MapViewParams {
  int rays{32};              ///< rays across the region's cone, each way
  double tan_half_x{0.69};   ///< the frustum: tan of the half angles of view
  double tan_half_y{0.39};
  Eigen::Vector3d center_W{Eigen::Vector3d::Zero()};  ///< the gain region's centre
  double radius{0.12};       ///< m: the gain region's radius
  double ooi_weight{1.0};    ///< an OOI voxel's worth in unknown voxels
};

struct MapViewGain {
  int unknown{0};  ///< voxels
  int ooi{0};      ///< voxels
  double score(double ooi_weight = 1.0) const { return unknown + ooi_weight * ooi; }
};

class MapViewScorer final : public ViewScorer {
 public:
  /// Keeps a reference to `map`, which must outlive it.
  MapViewScorer(const VoxelMap& map, const MapViewParams& params);
  MapViewGain Gain(const Eigen::Isometry3d& X_WC) const;
  double Score(const Eigen::Isometry3d& X_WC) const override { return Gain(X_WC).score(params_.ooi_weight); }

 private:
  const VoxelMap& map_;
  MapViewParams params_;
};

}  // namespace unveil
