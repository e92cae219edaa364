#pragma once
/// @file
/// What a camera pose would reveal, scored on the robot's own voxel map
/// (lib/safety/voxel_map.h) rather than on a rendering of the scene: nbv's
/// score without an oracle, after the ROI-targeted information gain of the
/// ROI viewpoint planner (Zaenker et al., ICRA 2021). Rays are cast from the
/// pose through a grid of directions over its view's frustum; each walks
/// the map's voxels from the camera centre until the first occupied one,
/// or until it leaves the gain region, a sphere about the ROI centre. A
/// view's gain counts, each voxel once:
///   - unknown: the unknown voxels inside the region that its rays cross
///     before anything occupied (optimistic: an unknown voxel does not
///     block the ray), what the view would observe for the first time;
///   - ooi: the occupied OOI voxels inside the region its rays reach first,
///     what it would see of the OOI.
/// The score is their sum (both in voxels), so that a view is worth what
/// it shows of the OOI plus what it would find out around it.

#include <Eigen/Geometry>

#include "lib/controller/view_scorer.h"
#include "lib/safety/voxel_map.h"

namespace unveil {

struct MapViewParams {
  int columns{32};           ///< rays across the view; its rows in proportion to the frustum
  double tan_half_x{0.69};   ///< the frustum: tan of the half angles of view
  double tan_half_y{0.39};
  Eigen::Vector3d center_W{Eigen::Vector3d::Zero()};  ///< the gain region's centre (the ROI centre)
  double radius{0.12};       ///< m: the gain region's radius
};

struct MapViewGain {
  int unknown{0};  ///< voxels
  int ooi{0};      ///< voxels
  double score() const { return unknown + ooi; }
};

class MapViewScorer final : public ViewScorer {
 public:
  /// Keeps a reference to `map`, which must outlive it.
  MapViewScorer(const VoxelMap& map, const MapViewParams& params);
  MapViewGain Gain(const Eigen::Isometry3d& X_WC) const;
  double Score(const Eigen::Isometry3d& X_WC) const override { return Gain(X_WC).score(); }
  int rows() const { return rows_; }

 private:
  const VoxelMap& map_;
  MapViewParams params_;
  int rows_{1};
};

}  // namespace unveil
