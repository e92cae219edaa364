#include "lib/calibration/chessboard.h"

#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "lib/common/check.h"

namespace unveil {

void ChessboardSpec::Validate() const {
  UNVEIL_THROW_UNLESS(cols >= 3 && rows >= 3 && cols <= 100 && rows <= 100,
                      "chessboard: inner_corners must be 3-100 each, got " << cols << " x " << rows);
  UNVEIL_THROW_UNLESS((cols + rows) % 2 == 1, "chessboard: inner_corners must be one odd and one even (a board "
                                              "that looks different turned half round), got "
                                                  << cols << " x " << rows);
  UNVEIL_THROW_UNLESS(std::isfinite(square) && square > 0.0 && square <= 1.0,
                      "chessboard: square must be in (0, 1] m, got " << square);
}

cv::Mat ChessboardSpec::Image(int pixels_per_square) const {
  Validate();
  UNVEIL_THROW_UNLESS(pixels_per_square >= 2, "chessboard: need >= 2 pixels a square, got " << pixels_per_square);
  const int n = pixels_per_square;
  cv::Mat image((rows + 3) * n, (cols + 3) * n, CV_8UC1, cv::Scalar(255));
  for (int j = 0; j <= rows; ++j) {
    for (int i = 0; i <= cols; ++i) {
      if ((i + j) % 2 == 0) image(cv::Rect((i + 1) * n, (j + 1) * n, n, n)).setTo(cv::Scalar(0));
    }
  }
  return image;
}

std::optional<ChessboardView> DetectChessboard(const cv::Mat& image, const CameraIntrinsics& intrinsics,
                                               const ChessboardSpec& spec) {
  spec.Validate();
  UNVEIL_THROW_UNLESS(!image.empty() && (image.type() == CV_8UC3 || image.type() == CV_8UC1),
                      "chessboard: expected an 8-bit colour or grey image");
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = image;
  }
  const cv::Size pattern(spec.cols, spec.rows);
  std::vector<cv::Point2f> corners;
  // The sector-based finder (Duda and Frese 2018): sub-pixel corners of
  // its own, and it finds boards the quad-based finder misses at a slant.
  if (!cv::findChessboardCornersSB(grey, pattern, corners,
                                   cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_ACCURACY)) {
    return std::nullopt;
  }
  const auto at = [&](int i, int j) -> cv::Point2f& { return corners[static_cast<std::size_t>(j * spec.cols + i)]; };
  // The order: right-handed first (seen from the front, x to the right
  // of y's direction turned by +90° in the image, whose y is down), then
  // the first square black.
  const cv::Point2f dx = at(1, 0) - at(0, 0), dy = at(0, 1) - at(0, 0);
  if (dx.x * dy.y - dx.y * dy.x < 0.0f) {
    for (int j = 0; j < spec.rows; ++j) std::reverse(&at(0, j), &at(0, j) + spec.cols);
  }
  std::vector<cv::Point2f> grid;
  for (int j = 0; j < spec.rows; ++j) {
    for (int i = 0; i < spec.cols; ++i) grid.emplace_back(static_cast<float>(i), static_cast<float>(j));
  }
  const cv::Mat H = cv::findHomography(grid, corners);
  if (H.empty()) return std::nullopt;
  const auto shade = [&](double i, double j) {
    std::vector<cv::Point2f> in{cv::Point2f(static_cast<float>(i), static_cast<float>(j))}, out;
    cv::perspectiveTransform(in, out, H);
    const int x = static_cast<int>(std::lround(out[0].x)), y = static_cast<int>(std::lround(out[0].y));
    if (x < 0 || y < 0 || x >= grey.cols || y >= grey.rows) return -1;
    return static_cast<int>(grey.at<std::uint8_t>(y, x));
  };
  const int first = shade(-0.5, -0.5), last = shade(spec.cols - 0.5, spec.rows - 0.5);
  if (first < 0 || last < 0) return std::nullopt;  // the end squares out of the image
  if (first > last) std::reverse(corners.begin(), corners.end());
  std::vector<cv::Point3f> board;
  for (int j = 0; j < spec.rows; ++j) {
    for (int i = 0; i < spec.cols; ++i) {
      board.emplace_back(static_cast<float>(i * spec.square), static_cast<float>(j * spec.square), 0.0f);
    }
  }
  const cv::Matx33d K(intrinsics.fx, 0.0, intrinsics.cx, 0.0, intrinsics.fy, intrinsics.cy, 0.0, 0.0, 1.0);
  cv::Mat rvec, tvec;
  if (!cv::solvePnP(board, corners, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_ITERATIVE)) return std::nullopt;
  std::vector<cv::Point2f> projected;
  cv::projectPoints(board, rvec, tvec, K, cv::noArray(), projected);
  double sum = 0.0;
  for (std::size_t k = 0; k < corners.size(); ++k) {
    const cv::Point2f e = projected[k] - corners[k];
    sum += static_cast<double>(e.x * e.x + e.y * e.y);
  }
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  ChessboardView view;
  Eigen::Matrix3d R_CT;
  cv::cv2eigen(R, R_CT);
  view.X_CT.linear() = R_CT;
  view.X_CT.translation() << tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2);
  view.reprojection_rms = std::sqrt(sum / static_cast<double>(corners.size()));
  return view;
}

}  // namespace unveil
