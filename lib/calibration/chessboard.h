#pragma once
/// @file
/// A chessboard calibration target: its pose in the camera from one colour
/// image (OpenCV's sector-based corner finder, to sub-pixel, then the
/// board's pose by solvePnP on the camera's intrinsics; the image is taken as
/// undistorted, as a RealSense colour stream's is to within its model).
///
/// The board's frame T: x along the rows of `cols` corners, y along the
/// columns of `rows` corners, z into the board, the origin at an inner
/// corner next to a black corner square; of the two such, the one from
/// which x, y and z into the board are right-handed: looking at the
/// board's face with that black square at the top left, x runs to the right
/// and y down (as ChessboardSpec::Image draws it). OpenCV may list the corners from either
/// end; a board whose squares per side are one odd and one even looks
/// different turned half round, so the colour of the first square in the
/// image settles which end is first (the view is not used when the two end
/// squares are too alike to tell). Such a board is required.

#include <optional>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "lib/perception/intrinsics.h"

namespace unveil {

struct ChessboardSpec {
  int cols{9};           ///< inner corners along a row (squares: cols + 1)
  int rows{6};           ///< inner corners along a column (squares: rows + 1)
  double square{0.025};  ///< m: a square's side
  /// Throws InputError naming the field: at least 3 x 3 corners, one count
  /// odd and one even, a square > 0.
  void Validate() const;
  /// The board's squares as an 8-bit grey image, `pixels_per_square` each,
  /// with a white margin of one square round them (the corner finder needs
  /// it); row 0 at the top, square (0, 0) black.
  cv::Mat Image(int pixels_per_square) const;
};

struct ChessboardView {
  Eigen::Isometry3d X_CT{Eigen::Isometry3d::Identity()};  ///< the board in the camera
  double reprojection_rms{0.0};  ///< pixels, of the corners under X_CT
};

/// The board's pose in `bgr` (CV_8UC3) or in a grey image (CV_8UC1), or
/// none when it is not found whole.
std::optional<ChessboardView> DetectChessboard(const cv::Mat& image, const CameraIntrinsics& intrinsics,
                                               const ChessboardSpec& spec);

}  // namespace unveil
