#pragma once
/// @file
/// The files of a hand-eye calibration (unveil-handeye). The pairs: what
/// the recording (scripts/, or unveil-make-handeye-views in simulation)
/// writes beside its images,
///   intrinsics: {fx: 910, fy: 910, cx: 640, cy: 360}   # the colour stream's, pixels
///   board: {inner_corners: [9, 6], square: 0.02}      # corners per row and column; m
///   poses:
///     - {joints: [q1, ..., q6], image: view_01.png}    # degrees, as a scene's start_joints
///     - {flange: {position: [x, y, z], rpy: [r, p, y]}, image: view_02.png}
///                                    # or the flange in the arm's base: m, degrees
///     - {tcp_pose: [x, y, z, rx, ry, rz], image: view_03.png}
///                                    # or as UR's controller reports it (zero TCP offset):
///                                    # m, a rotation vector in rad
/// (image paths relative to the file). The result: the mount in the form a
/// scene or experiment file takes it (lib/robot/robot_cell.h), and how well
/// it fits,
///   camera: {mount: {position: [...], rpy: [...]}}      # m, degrees, in the flange frame
///   calibration: {pairs: FILE, poses: 15, boards_found: 15,
///                 translation_rms_mm: ..., translation_max_mm: ...,
///                 rotation_rms_deg: ..., rotation_max_deg: ...}

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "lib/calibration/chessboard.h"
#include "lib/calibration/hand_eye.h"
#include "lib/perception/intrinsics.h"
#include "lib/robot/ur5e.h"

namespace unveil {

struct HandEyePose {
  Eigen::Isometry3d X_BE{Eigen::Isometry3d::Identity()};  ///< the flange in the base
  std::string image;  ///< as the file gives it
  std::string image_path;  ///< resolved against the file's folder
  std::optional<Joints> joints;  ///< rad, when the file gives joints
};

struct HandEyePairsFile {
  CameraIntrinsics intrinsics;
  ChessboardSpec board;
  std::vector<HandEyePose> poses;
};

/// Reads a pairs file; InputError "FILE:LINE: field: ..." for a bad one
/// (fewer than 3 poses included). Joints go through the UR5e's kinematics.
HandEyePairsFile LoadHandEyePairs(const std::string& path);
/// Writes one (joints where a pose has them, else the flange pose).
void SaveHandEyePairs(const std::string& path, const HandEyePairsFile& pairs);

/// Each image's board, and the mount from those found.
struct HandEyeFileResult {
  std::vector<std::optional<ChessboardView>> views;  ///< per pose of the file
  std::vector<std::size_t> used;                     ///< the poses whose board was found
  HandEyeResult result;                              ///< its residuals in the order of `used`
};
/// Reads each pose's image (InputError naming the image and the pairs file
/// when it cannot), finds the board, and solves the mount from the poses
/// where it is found (InputError when fewer than 3 are).
HandEyeFileResult CalibrateFromPairs(const HandEyePairsFile& file, const std::string& path);

/// Writes the mount file (above); `pairs_path` and the counts for its record.
void SaveMountFile(const std::string& path, const Eigen::Isometry3d& X_EC, const HandEyeResiduals& residuals,
                   const std::string& pairs_path, int poses, int boards_found);

}  // namespace unveil
