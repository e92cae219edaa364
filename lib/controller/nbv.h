#pragma once
/// @file
/// The `nbv` baseline, a local next-best-view planner (after the sampling-
/// based local NBV of Burusa et al. 2024): at a decision, `candidates`
/// camera poses on the sphere about the ROI centre through the camera, in
/// the cap of half-angle `cone` about the camera's direction from it, each
/// looking at the ROI centre with the least roll from the camera's, are
/// scored (ViewScorer) with the current pose; the best, if it beats the
/// current view by more than `map_min_improvement` (`min_improvement` for
/// the oracle), becomes the goal, which the camera translates to,
/// v = min(speed, gain·‖e‖)·e/‖e‖ (e = goal − camera centre), while v_c1
/// keeps the ROI centred. The next cloud makes the next decision within
/// `reached` of the goal, or once the camera has stalled short of it (three
/// clouds running without the goal getting nearer by 5 %, or 2 mm: v_c1
/// holding it at the ROI's radius, an arm at a limit). Once no candidate
/// improves, the planner stops (it has converged).
///
/// Its views are scored on its own voxel map (lib/safety/voxel_map.h) of
/// the clouds it is given, by the unknown and OOI voxels each would reveal
/// in a region (MapViewScorer): within `map_ooi_radius` of the component-
/// wise median of the OOI voxels on the map within `map_radius` of the ROI
/// centre, or,
/// before it has seen any, within `map_radius` of the ROI centre: what a
/// robot has, so that it runs in unveil-servo and unveil-replay. The map
/// is its own rather than the safety filter's, so that it runs with the
/// filter off (with the filter on, both maps take the same clouds). A view
/// casts its rays within the frustum its clouds show: the largest |x/z|
/// and |y/z| of any point it was given (MapViewParams' until a cloud has
/// points). `nbv-oracle` (oracle on) scores the same candidates on
/// renderings of the simulated scene's ground truth instead: an upper bound
/// that no robot has.

#include <vector>

#include <Eigen/Geometry>

#include "lib/common/yaml_fields.h"

namespace unveil {

struct ControllerEntry;

struct NbvParams {
  int candidates{16};
  double cone{0.52};             ///< rad (30°)
  double speed{0.1};             ///< m/s
  double gain{2.0};              ///< 1/s
  double reached{0.005};         ///< m
  double min_improvement{1.0};   ///< nbv-oracle's: OOI pixels a candidate must beat the current view by
  double map_radius{0.12};       ///< m: the region about the ROI centre whose voxels a view's score counts ...
  double map_ooi_radius{0.05};   ///< m: ... or, once OOI voxels are on the map in it, the one about their median
  double map_ooi_weight{30.0};   ///< an OOI voxel's worth in a view's score on the map, in unknown voxels
  double map_min_improvement{30.0};  ///< the score on the map a candidate must beat the current view by
  int map_rays{32};              ///< rays across the region, each way, for a view scored on the map
  bool map_beyond_box{false};    ///< the map casts the rays that end beyond its box (VoxelMapParams::rays_beyond_box)
  bool oracle{false};            ///< score on renderings of the true scene (nbv-oracle), not on the map

  /// The task file's fields (nbv_candidates, nbv_cone, ...).
  std::vector<YamlField> Fields();
  /// Throws InputError naming the first invalid field.
  void Validate() const;
};

/// Candidate camera poses of nbv: on the sphere about `center_W` through
/// X_WC's centre, in the cap of half-angle `cone` about its direction from
/// the centre (a Fibonacci spiral on the cap), each looking at the centre
/// with the camera's y axis as near X_WC's as can be.
std::vector<Eigen::Isometry3d> NbvCandidates(const Eigen::Isometry3d& X_WC, const Eigen::Vector3d& center_W,
                                             int count, double cone);

/// nbv's registry entry (lib/controller/registry.h).
ControllerEntry NbvEntry();

}  // namespace unveil
