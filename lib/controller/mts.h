#pragma once
/// @file
/// The `mts` baseline (after Lehnert et al., "3D Move to See", IROS 2019):
/// with each cloud, nine views on a 3x3 grid of `spacing` in the camera's
/// image plane around the real one are scored (ViewScorer: the OOI pixels
/// each would see); the gradient of the score is the least-squares plane's
/// slope, g = (Σ i·f_ij, Σ j·f_ij)/(6·spacing), and the camera translates
/// along it at `speed`, while v_c1 keeps it in the ROI and centred. Zero
/// when every view scores the same (nothing to climb: no OOI in any view).
/// Its views are rendered from a simulated scene and segmented as the
/// camera's images are.

#include <vector>

#include "lib/common/yaml_fields.h"

namespace unveil {

struct ControllerEntry;

struct MtsParams {
  double spacing{0.03};  ///< m between the grid's views
  double speed{0.1};     ///< m/s along the gradient
  /// Where the UR5e is simulated, each view's score also counts
  /// manipulability_weight·m(q_view)/m(q) (ManipulabilityViewScorer in
  /// sim/ur5e_robot.h): with no OOI pixel in any view, the camera climbs the
  /// arm's manipulability; 0: the OOI pixels alone.
  double manipulability_weight{1.0};  ///< score (OOI pixels) at the current manipulability

  /// The task file's fields (mts_spacing, mts_speed, mts_manipulability_weight).
  std::vector<YamlField> Fields();
  /// Throws InputError naming the first invalid field.
  void Validate() const;
};

/// mts's registry entry (lib/controller/registry.h).
ControllerEntry MtsEntry();

}  // namespace unveil
