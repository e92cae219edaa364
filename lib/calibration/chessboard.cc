#include "lib/calibration/chessboard.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "lib/common/check.h"

namespace unveil {
namespace {

// Grey levels between the board's black and white end squares below which
// the view's corner order is not trusted.
constexpr double kMinEndContrast = 40.0;

}  // namespace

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
  // The order. First right-handed: with the image's y down, dx × dy > 0
  // when the board's z (x along a row, y down the columns) points away
  // from the camera; else each row is reversed. Then the first square
  // black: the two end squares (0, 0) and (cols, rows) differ in colour,
  // and the list is reversed when the first is the lighter.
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
  // A square's mean grey over its middle third (a 5 x 5 sampling), or −1
  // when part of it lies outside the image.
  const auto shade = [&](double i, double j) {
    std::vector<cv::Point2f> in, out;
    for (int a = -2; a <= 2; ++a) {
      for (int b = -2; b <= 2; ++b) {
        in.emplace_back(static_cast<float>(i + a / 12.0), static_cast<float>(j + b / 12.0));
      }
    }
    cv::perspectiveTransform(in, out, H);
    double sum = 0.0;
    for (const cv::Point2f& p : out) {
      const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
      if (x < 0 || y < 0 || x >= grey.cols || y >= grey.rows) return -1.0;
      sum += grey.at<std::uint8_t>(y, x);
    }
    return sum / static_cast<double>(out.size());
  };
  const double first = shade(-0.5, -0.5), last = shade(spec.cols - 0.5, spec.rows - 0.5);
  // Either end square outside the image, or the two too alike to tell
  // (glare, shadow): the order is not known, and the view is not used.
  if (first < 0.0 || last < 0.0 || std::abs(first - last) < kMinEndContrast) return std::nullopt;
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
