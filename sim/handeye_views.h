#pragma once
/// @file
/// Hand-eye calibration in the simulator: a chessboard target as a
/// textured quad (lib/calibration/chessboard.h), and the arm's views of it
/// the way an operator takes them on the bench: the camera 0.3-0.45 m from
/// the board's centre, looking at it, tilted by up to a set angle from the
/// board's normal about axes in every direction and turned about its own
/// axis, each pose reached by the arm's inverse kinematics.

#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "lib/calibration/chessboard.h"
#include "lib/robot/ur5e.h"
#include "sim/raycast_camera.h"
#include "sim/triangle_mesh.h"

namespace unveil {

/// The board (its white margin included) as one quad in the world, its
/// frame T (lib/calibration/chessboard.h) at X_WT; the texture is the
/// board's image at `pixels_per_square`, mapped texel for texel.
std::shared_ptr<const TriangleMesh> ChessboardMesh(const ChessboardSpec& spec, const Eigen::Isometry3d& X_WT,
                                                   int pixels_per_square = 32);

struct HandEyeViewParams {
  int poses{15};
  double distance_min{0.30}, distance_max{0.45};  ///< m, camera to the board's centre
  double max_tilt{0.6};   ///< rad from the board's normal (about 35°)
  double max_turn{0.6};   ///< rad about the camera's axis
  unsigned seed{1};
};

/// Joint positions whose camera views the board's centre as the params
/// ask, each solved from the previous (the first from q_start); a drawn
/// pose the arm cannot reach is drawn again (at most 50 times a pose).
/// Throws InputError when poses cannot be found.
std::vector<Joints> HandEyeViews(const Ur5eModel& model, const ChessboardSpec& spec, const Eigen::Isometry3d& X_WT,
                                 const Joints& q_start, const HandEyeViewParams& params = {});

/// Renders the views of the board that `truth`'s camera takes (its mount
/// may differ from the one a file gives: what calibration is for) with
/// `camera` (the Embree engine, every pixel), writes each as
/// `out_dir`/view_NN.png and the pairs file `out_dir`/pairs.yaml with the
/// joints, and returns the file's path.
std::string WriteHandEyeViews(const Ur5eModel& truth, const RaycastCameraParams& camera, const ChessboardSpec& spec,
                              const Eigen::Isometry3d& X_WT, const std::vector<Joints>& views,
                              const std::string& out_dir);

}  // namespace unveil
