#pragma once
/// @file
/// The depth-cleaning stage of the cloud (RgbdToCloud), for a real depth
/// camera. A D435's depth has holes (0: dropped anyway), noise growing with
/// z², and flying pixels along depth edges: mixed depths between a near leaf
/// and the far background, which become obstacle points on the rays to the
/// OOI, exactly where v_c2 acts. Two tests, both at the cloud's stride, both
/// off by default (the simulator's clean renders need neither):
///  - a local range test: a pixel is dropped when a 4-neighbour with a
///    return is nearer by more than edge_ratio·z (the far side of a depth
///    edge, and the flying pixels on it), or when along one axis one
///    neighbour is farther by more than that and the other is not (the near
///    side, and flying pixels pushed back less than the ratio). A pixel whose
///    two neighbours of an axis are both farther is a ridge, an object one
///    pixel wide (a wire, a thin stalk), and stays, so that the safety
///    filter's map holds the wire a far stride sees that thin. An object two
///    pixels wide is all edge: at the simulator's stride 5 the 8 mm stalk
///    is, and the test erases most of it; at stride 2 about half stays;
///  - a speckle filter: the pixels left are grouped into regions of
///    4-neighbours whose depths differ by at most speckle_max_step; regions
///    of fewer than speckle_max_area pixels are dropped (flying pixels the
///    range test left in a hole, isolated returns).
/// Its fields live in the perception file with the segmentation's
/// (--segmentation FILE; LoadSegmentationParams()).

#include <vector>

#include "lib/common/yaml_fields.h"

namespace unveil {

struct DepthCleaning {
  double edge_ratio{0.0};         ///< the range test's ratio, in [0, 1); 0: off
  int speckle_max_area{0};        ///< px at the stride; 0: off
  double speckle_max_step{0.02};  ///< m
  bool any() const { return edge_ratio > 0.0 || speckle_max_area > 0; }
  /// Throws InputError naming the first invalid field (its file name).
  void Validate() const;
};

/// The fields as the perception file names them: depth_edge_ratio,
/// speckle_max_area, speckle_max_step.
std::vector<YamlField> DepthCleaningFields(DepthCleaning* cleaning);

}  // namespace unveil
