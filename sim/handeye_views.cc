#include "sim/handeye_views.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include <opencv2/imgcodecs.hpp>

#include "lib/calibration/hand_eye_file.h"
#include "lib/common/check.h"

namespace unveil {
namespace {

// The board's centre in its frame T: its squares span (cols + 1) x (rows + 1)
// from (-1, -1) squares of the first inner corner.
Eigen::Vector3d CentreInBoard(const ChessboardSpec& spec) {
  return Eigen::Vector3d(0.5 * (spec.cols - 1) * spec.square, 0.5 * (spec.rows - 1) * spec.square, 0.0);
}

}  // namespace

std::shared_ptr<const TriangleMesh> ChessboardMesh(const ChessboardSpec& spec, const Eigen::Isometry3d& X_WT,
                                                   int pixels_per_square) {
  const cv::Mat grey = spec.Image(pixels_per_square);
  auto texture = std::make_shared<Texture>();
  texture->path = "chessboard";
  texture->width = grey.cols;
  texture->height = grey.rows;
  texture->rgba.resize(static_cast<std::size_t>(grey.cols) * static_cast<std::size_t>(grey.rows) * 4);
  for (int r = 0; r < grey.rows; ++r) {
    for (int c = 0; c < grey.cols; ++c) {
      std::uint8_t* t = &texture->rgba[(static_cast<std::size_t>(r) * static_cast<std::size_t>(grey.cols) +
                                        static_cast<std::size_t>(c)) * 4];
      t[0] = t[1] = t[2] = grey.at<std::uint8_t>(r, c);
      t[3] = 255;
    }
  }
  // The image's corners in T: its top-left is two squares before the first
  // inner corner along x and y (the margin and the first square).
  const double s = spec.square;
  const double x0 = -2.0 * s, y0 = -2.0 * s, x1 = x0 + (spec.cols + 3) * s, y1 = y0 + (spec.rows + 3) * s;
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->name = "chessboard";
  // Texture v runs up the image (lib: (0, 0) bottom-left): the image's top
  // row, y0 in T, is v = 1.
  const std::array<Eigen::Vector3d, 4> corners_T{Eigen::Vector3d(x0, y0, 0), Eigen::Vector3d(x1, y0, 0),
                                                 Eigen::Vector3d(x1, y1, 0), Eigen::Vector3d(x0, y1, 0)};
  const std::array<Eigen::Vector2f, 4> uv{Eigen::Vector2f(0, 1), Eigen::Vector2f(1, 1), Eigen::Vector2f(1, 0),
                                          Eigen::Vector2f(0, 0)};
  for (int k = 0; k < 4; ++k) {
    mesh->vertices_W.push_back((X_WT * corners_T[static_cast<std::size_t>(k)]).cast<float>());
    mesh->uv.push_back(uv[static_cast<std::size_t>(k)]);
  }
  mesh->triangles = {{0, 1, 2}, {0, 2, 3}};
  mesh->material = {0, 0};
  MeshMaterial material;
  material.name = "chessboard";
  material.diffuse = texture;
  mesh->materials.push_back(material);
  ValidateMesh(*mesh);
  return mesh;
}

std::vector<Joints> HandEyeViews(const Ur5eModel& model, const ChessboardSpec& spec, const Eigen::Isometry3d& X_WT,
                                 const Joints& q_start, const HandEyeViewParams& params) {
  UNVEIL_THROW_UNLESS(params.poses >= 3, "hand-eye views: need >= 3 poses, got " << params.poses);
  UNVEIL_THROW_UNLESS(params.distance_min > 0.0 && params.distance_max >= params.distance_min,
                      "hand-eye views: need 0 < distance_min <= distance_max");
  std::mt19937 rng(params.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d centre_W = X_WT * CentreInBoard(spec);
  const Eigen::Vector3d normal_W = -X_WT.linear().col(2);  // out of the board's face
  // Two axes across the normal.
  const Eigen::Vector3d a = normal_W.unitOrthogonal(), b = normal_W.cross(a);
  std::vector<Joints> views;
  Joints q = q_start;
  for (int pose = 0; pose < params.poses; ++pose) {
    bool found = false;
    for (int attempt = 0; attempt < 50 && !found; ++attempt) {
      // The view's direction: tilted from the normal by up to max_tilt, the
      // tilt's azimuth uniform (sqrt: uniform over the cap's area).
      const double tilt = params.max_tilt * std::sqrt(u(rng)), azimuth = 2.0 * M_PI * u(rng);
      const Eigen::Vector3d toward_camera =
          std::cos(tilt) * normal_W + std::sin(tilt) * (std::cos(azimuth) * a + std::sin(azimuth) * b);
      const double distance = params.distance_min + (params.distance_max - params.distance_min) * u(rng);
      // The camera: z at the centre; x the board's x as near as it can be,
      // then turned about z.
      const Eigen::Vector3d z = -toward_camera;
      Eigen::Vector3d x = X_WT.linear().col(0) - X_WT.linear().col(0).dot(z) * z;
      x.normalize();
      const double turn = params.max_turn * (2.0 * u(rng) - 1.0);
      x = Eigen::AngleAxisd(turn, z) * x;
      Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
      X_WC.linear().col(0) = x;
      X_WC.linear().col(1) = z.cross(x);
      X_WC.linear().col(2) = z;
      X_WC.translation() = centre_W + distance * toward_camera;
      const std::optional<Joints> solved = SolveCameraPose(model, X_WC, q);
      if (solved) {
        q = *solved;
        views.push_back(q);
        found = true;
      }
    }
    UNVEIL_THROW_UNLESS(found, "hand-eye views: the arm reaches no view of the board for pose "
                                   << pose + 1 << " of " << params.poses << " (50 draws): move the board nearer");
  }
  return views;
}

std::string WriteHandEyeViews(const Ur5eModel& truth, const RaycastCameraParams& camera, const ChessboardSpec& spec,
                              const Eigen::Isometry3d& X_WT, const std::vector<Joints>& views,
                              const std::string& out_dir) {
  SceneGeometry geometry;
  geometry.meshes.push_back(ChessboardMesh(spec, X_WT));
  RaycastCameraParams params = camera;
  params.engine = RayEngine::kEmbree;
  params.stride = 1;
  RaycastCamera renderer(geometry, params);
  std::filesystem::create_directories(out_dir);
  HandEyePairsFile file;
  file.board = spec;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const RenderedFrame frame = renderer.Render(CameraPose(truth, views[i]));
    file.intrinsics = frame.intrinsics;
    char name[32];
    std::snprintf(name, sizeof(name), "view_%02zu.png", i + 1);
    const std::string path = (std::filesystem::path(out_dir) / name).string();
    UNVEIL_THROW_UNLESS(cv::imwrite(path, frame.bgr), path << ": cannot write the image");
    HandEyePose pose;
    pose.joints = views[i];
    pose.X_BE = FlangePose(truth, views[i]);
    pose.image = name;
    pose.image_path = path;
    file.poses.push_back(pose);
  }
  const std::string pairs = (std::filesystem::path(out_dir) / "pairs.yaml").string();
  SaveHandEyePairs(pairs, file);
  return pairs;
}

}  // namespace unveil
