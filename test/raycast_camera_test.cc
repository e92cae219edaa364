#include "sim/raycast_camera.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "lib/common/check.h"
#include "sim/scene_file.h"
#include "lib/robot/ur5e.h"

namespace unveil {
namespace {

// A 64x48 camera with f = 50 px, looking along the world's +z (X_WC = I).
RaycastCameraParams SmallCamera() {
  RaycastCameraParams p;
  p.intrinsics = CameraIntrinsics{50.0, 50.0, 32.0, 24.0, 0.001};
  p.width = 64;
  p.height = 48;
  p.ambient = 0.3;
  return p;
}

Primitive Box(const std::string& name, const Eigen::Vector3d& center, const Eigen::Vector3d& half,
              const Eigen::Vector3d& rgb, bool ooi = false) {
  Primitive p;
  p.name = name;
  p.shape = PrimitiveShape::kBox;
  p.X_WP = Eigen::Translation3d(center) * Eigen::Isometry3d::Identity();
  p.size = half;
  p.color_rgb = rgb;
  p.ooi = ooi;
  return p;
}

// A wall facing the camera at z = 1: depth 1 everywhere (depth is along the
// optical axis, not the ray), and Lambert shading from the headlight,
// colour·(ambient + (1 − ambient)·cos) with cos = 1/‖(x, y, 1)‖ at pixel
// (x, y) in normalised coordinates.
TEST(RaycastCamera, WallDepthAndLambertShading) {
  const Eigen::Vector3d rgb(0.2, 0.6, 1.0);
  RaycastCamera camera({Box("wall", {0, 0, 1.05}, {5, 5, 0.05}, rgb)}, SmallCamera());
  const RenderedFrame f = camera.Render(Eigen::Isometry3d::Identity());
  ASSERT_EQ(f.bgr.cols, 64);
  ASSERT_EQ(f.bgr.rows, 48);
  for (int r = 0; r < 48; r += 7) {
    for (int c = 0; c < 64; c += 9) {
      EXPECT_NEAR(f.depth.at<float>(r, c), 1.0f, 1e-5) << r << "," << c;
      const double x = (c - 32) / 50.0, y = (r - 24) / 50.0;
      const double shade = 0.3 + 0.7 / std::sqrt(x * x + y * y + 1.0);
      const cv::Vec3b bgr = f.bgr.at<cv::Vec3b>(r, c);
      EXPECT_NEAR(bgr[0], 255.0 * rgb.z() * shade, 1.5) << r << "," << c;  // blue
      EXPECT_NEAR(bgr[1], 255.0 * rgb.y() * shade, 1.5) << r << "," << c;
      EXPECT_NEAR(bgr[2], 255.0 * rgb.x() * shade, 1.5) << r << "," << c;
    }
  }
  EXPECT_EQ(cv::countNonZero(f.ooi_mask), 0);
}

// A sphere straight ahead: depth at the centre pixel = distance − radius;
// an OOI sphere is in the mask exactly where it is seen.
TEST(RaycastCamera, SphereDepthAndMask) {
  Primitive ball;
  ball.name = "ball";
  ball.shape = PrimitiveShape::kSphere;
  ball.X_WP = Eigen::Translation3d(0, 0, 2.0) * Eigen::Isometry3d::Identity();
  ball.size = Eigen::Vector3d(0.25, 0, 0);
  ball.ooi = true;
  RaycastCamera camera({ball}, SmallCamera());
  const RenderedFrame f = camera.Render(Eigen::Isometry3d::Identity());
  EXPECT_NEAR(f.depth.at<float>(24, 32), 1.75f, 1e-5);
  EXPECT_EQ(f.ooi_mask.at<std::uint8_t>(24, 32), 255);
  EXPECT_EQ(f.ooi_mask.at<std::uint8_t>(0, 0), 0);
  EXPECT_EQ(f.depth.at<float>(0, 0), 0.0f);  // background: no return
  // The disc the sphere projects to: radius ≈ f·r/√(d² − r²) px.
  const double radius_px = 50.0 * 0.25 / std::sqrt(4.0 - 0.0625);
  EXPECT_NEAR(cv::countNonZero(f.ooi_mask), M_PI * radius_px * radius_px, 0.15 * M_PI * radius_px * radius_px);
  EXPECT_EQ(cv::countNonZero(f.ooi_mask), cv::countNonZero(f.depth > 0));
}

// A leaf (disc) in front of an OOI stalk hides it where it covers it.
TEST(RaycastCamera, LeafOccludesTheStalk) {
  Primitive leaf;
  leaf.name = "leaf";
  leaf.shape = PrimitiveShape::kDisc;
  leaf.X_WP = Eigen::Translation3d(0, 0, 0.6) * Eigen::Isometry3d::Identity();
  leaf.size = Eigen::Vector3d(0.1, 0.05, 0);
  leaf.color_rgb = Eigen::Vector3d(0.2, 0.7, 0.2);
  RaycastCamera camera({Box("stalk", {0, 0, 1.0}, {0.03, 0.4, 0.02}, {0.9, 0.1, 0.1}, true), leaf},
                       SmallCamera());
  const RenderedFrame f = camera.Render(Eigen::Isometry3d::Identity());
  EXPECT_EQ(f.ooi_mask.at<std::uint8_t>(24, 32), 0);          // behind the leaf
  EXPECT_NEAR(f.depth.at<float>(24, 32), 0.6f, 1e-5);
  EXPECT_EQ(f.ooi_mask.at<std::uint8_t>(6, 32), 255);          // above it: y = −0.36·z
  EXPECT_NEAR(f.depth.at<float>(6, 32), 0.98f, 1e-5);  // oblique: exact ray casts
  // Seen from the side (the camera moved 0.3 m along +x) the leaf, nearer,
  // shifts more in the image than the stalk (parallax) and uncovers it.
  const Eigen::Isometry3d moved = Eigen::Translation3d(0.3, 0, 0) * Eigen::Isometry3d::Identity();
  EXPECT_GT(cv::countNonZero(camera.Render(moved).ooi_mask), cv::countNonZero(f.ooi_mask));
}

// One thread or two: the same images, pixel for pixel.
TEST(RaycastCamera, ThreadsDoNotChangeTheImage) {
  std::vector<Primitive> scene = {Box("wall", {0, 0, 2.05}, {5, 5, 0.05}, {0.5, 0.5, 0.5}),
                                  Box("stalk", {0.1, 0, 1.0}, {0.02, 0.3, 0.02}, {1, 0, 0}, true)};
  RaycastCameraParams p = SmallCamera();
  p.threads = 1;
  RaycastCamera one(scene, p);
  p.threads = 2;
  RaycastCamera two(scene, p);
  ASSERT_EQ(two.threads(), 2);
  const Eigen::Isometry3d X = Eigen::Translation3d(0.05, -0.02, 0.1) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY());
  const RenderedFrame a = one.Render(X), b = two.Render(X);
  EXPECT_EQ(cv::norm(a.bgr, b.bgr, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.ooi_mask, b.ooi_mask, cv::NORM_INF), 0.0);
}

// Depth range: nearer than min_depth has depth 0 (the colour is still seen),
// farther than max_depth is not hit at all.
TEST(RaycastCamera, DepthRange) {
  RaycastCameraParams p = SmallCamera();
  RaycastCamera near({Box("near", {0, 0, 0.08}, {5, 5, 0.02}, {1, 1, 1})}, p);
  const RenderedFrame n = near.Render(Eigen::Isometry3d::Identity());
  EXPECT_EQ(cv::countNonZero(n.depth), 0);
  EXPECT_GT(n.bgr.at<cv::Vec3b>(24, 32)[0], 250);
  RaycastCamera far({Box("far", {0, 0, 5.0}, {5, 5, 0.02}, {1, 1, 1})}, p);
  const RenderedFrame f = far.Render(Eigen::Isometry3d::Identity());
  EXPECT_EQ(cv::countNonZero(f.depth), 0);
  EXPECT_EQ(f.bgr.at<cv::Vec3b>(24, 32), cv::Vec3b(217, 204, 191));  // the background
}

// An object off the axis, up and to the left in the image (x < 0, y < 0 in
// the camera frame), lands at the pixel its intrinsics predict, and not at
// the mirrored one; the same with the strided intrinsics.
TEST(RaycastCamera, OffAxisProjection) {
  const Eigen::Vector3d p_C(-0.3, -0.2, 1.5);
  for (const int stride : {1, 4}) {
    RaycastCameraParams p = SmallCamera();
    p.stride = stride;
    RaycastCamera camera({Box("cube", p_C, {0.1, 0.1, 0.03}, {1, 0, 0}, true)}, p);
    const RenderedFrame f = camera.Render(Eigen::Isometry3d::Identity());
    const double z = p_C.z() - 0.03;  // the face toward the camera
    const int u = static_cast<int>(std::lround(f.intrinsics.fx * p_C.x() / z + f.intrinsics.cx));
    const int v = static_cast<int>(std::lround(f.intrinsics.fy * p_C.y() / z + f.intrinsics.cy));
    ASSERT_GE(u, 0);
    ASSERT_GE(v, 0);
    EXPECT_EQ(f.ooi_mask.at<std::uint8_t>(v, u), 255) << "stride " << stride;
    EXPECT_NEAR(f.depth.at<float>(v, u), z, 1e-5) << "stride " << stride;
    EXPECT_EQ(f.ooi_mask.at<std::uint8_t>(f.bgr.rows - 1 - v, f.bgr.cols - 1 - u), 0) << "stride " << stride;
    EXPECT_EQ(f.ooi_mask.at<std::uint8_t>(v, f.bgr.cols - 1 - u), 0) << "stride " << stride;
  }
}

// Stride: a smaller image with scaled intrinsics that still project right.
TEST(RaycastCamera, StrideScalesIntrinsics) {
  RaycastCameraParams p = SmallCamera();
  p.stride = 4;
  RaycastCamera camera({Box("wall", {0, 0, 1.05}, {5, 5, 0.05}, {0.5, 0.5, 0.5})}, p);
  const RenderedFrame f = camera.Render(Eigen::Isometry3d::Identity());
  EXPECT_EQ(f.bgr.cols, 16);
  EXPECT_EQ(f.bgr.rows, 12);
  EXPECT_DOUBLE_EQ(f.intrinsics.fx, 12.5);
  EXPECT_DOUBLE_EQ(f.intrinsics.cx, 8.0);
}

// Seeded noise: the same seed gives the same frames; depth noise grows with
// z² (σ ≈ depth_noise at z = 1 m).
TEST(RaycastCamera, SeededNoise) {
  RaycastCameraParams p = SmallCamera();
  p.depth_noise = 0.01;
  p.color_noise = 3.0;
  const std::vector<Primitive> wall = {Box("wall", {0, 0, 1.05}, {5, 5, 0.05}, {0.5, 0.5, 0.5})};
  RaycastCamera a(wall, p), b(wall, p);
  const RenderedFrame fa = a.Render(Eigen::Isometry3d::Identity());
  const RenderedFrame fb = b.Render(Eigen::Isometry3d::Identity());
  EXPECT_EQ(cv::norm(fa.depth, fb.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(fa.bgr, fb.bgr, cv::NORM_INF), 0.0);
  cv::Scalar mean, sigma;
  cv::meanStdDev(fa.depth, mean, sigma);
  EXPECT_NEAR(mean[0], 1.0, 0.003);
  EXPECT_NEAR(sigma[0], 0.01, 0.002);
  EXPECT_GT(cv::norm(fa.depth, a.Render(Eigen::Isometry3d::Identity()).depth, cv::NORM_INF), 0.0);
}

TEST(RaycastCamera, BadPrimitiveIsNamed) {
  Primitive bad = Box("leaf3", {0, 0, 1}, {0.1, -0.2, 0.1}, {0.5, 0.5, 0.5});
  try {
    RaycastCamera camera({bad}, SmallCamera());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "primitive 'leaf3': half extent y must be > 0, got -0.2");
  }
}

// A thin vertical cylinder (the stalk: radius 4 mm) 0.5 m ahead, seen by a
// camera with f = 1000 px: its silhouette is |x| ≤ f·r/√(d² − r²) = 8.0002
// px about the centre, 17 pixel centres on each row. (Bullet's GJK ray test,
// the reference engine, sees it 6 px wide: it thins shapes of a few mm.)
TEST(RaycastCamera, ThinShapesHaveTheirGeometricWidth) {
  RaycastCameraParams params = SmallCamera();
  params.intrinsics = CameraIntrinsics{1000.0, 1000.0, 32.0, 24.0, 0.001};
  Primitive stalk;
  stalk.name = "stalk";
  stalk.shape = PrimitiveShape::kCylinder;
  stalk.X_WP = Eigen::Translation3d(0, 0, 0.5) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
  stalk.size = Eigen::Vector3d(0.004, 0.004, 0.1);
  stalk.ooi = true;
  for (const RayEngine engine : {RayEngine::kAnalytic, RayEngine::kBullet}) {
    params.engine = engine;
    RaycastCamera camera({stalk}, params);
    const RenderedFrame f = camera.Render(Eigen::Isometry3d::Identity());
    const int width = cv::countNonZero(f.ooi_mask.row(24));
    std::printf("%s engine: the stalk is %d px wide\n", engine == RayEngine::kAnalytic ? "analytic" : "bullet", width);
    if (engine == RayEngine::kAnalytic) {
      EXPECT_EQ(width, 17);  // c = 24..40
      EXPECT_EQ(cv::countNonZero(f.ooi_mask), 17 * 48);
      EXPECT_NEAR(f.depth.at<float>(24, 32), 0.5 - 0.004, 1e-6);
    }
  }
}

// The analytic engine's capsule and disc against hand geometry: a capsule
// end-on (the first hit is its front cap's pole), side-on (the body, and
// past the body's end the cap), and a disc face-on (flat depth inside the
// ellipse, nothing outside), from behind (both faces), edge-on (unseen).
TEST(RaycastCamera, CapsuleAndDiscDepths) {
  RaycastCameraParams params = SmallCamera();  // f = 50 px, centre (32, 24)
  Primitive capsule;
  capsule.name = "capsule";
  capsule.shape = PrimitiveShape::kCapsule;
  capsule.size = Eigen::Vector3d(0.05, 0.05, 0.1);  // radius 5 cm, half length 10 cm
  capsule.X_WP = Eigen::Translation3d(0, 0, 1.0) * Eigen::Isometry3d::Identity();  // axis along the view
  {
    RaycastCamera camera({capsule}, params);
    EXPECT_NEAR(camera.Render(Eigen::Isometry3d::Identity()).depth.at<float>(24, 32), 1.0 - 0.1 - 0.05, 1e-6);
  }
  capsule.X_WP = Eigen::Translation3d(0, 0, 1.0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY());  // axis x
  {
    RaycastCamera camera({capsule}, params);
    const RenderedFrame f = camera.Render(Eigen::Isometry3d::Identity());
    EXPECT_NEAR(f.depth.at<float>(24, 32), 1.0 - 0.05, 1e-6);  // the body
    // Pixel column 32 + 6 (x = 0.12 z): past the body's end (0.1 m), on the cap
    // sphere centred at (0.1, 0, 1): (0.12 z − 0.1)² + (z − 1)² = 0.05².
    const double a = 1 + 0.12 * 0.12, b = -2 * (0.012 + 1.0), c = 0.01 + 1.0 - 0.0025;
    const double z = (-b - std::sqrt(b * b - 4 * a * c)) / (2 * a);
    EXPECT_NEAR(f.depth.at<float>(24, 38), z, 1e-6);
  }
  Primitive leaf;
  leaf.name = "leaf";
  leaf.shape = PrimitiveShape::kDisc;
  leaf.size = Eigen::Vector3d(0.2, 0.1, 0.0);  // semi-axes 20 cm along x, 10 cm along y
  leaf.X_WP = Eigen::Translation3d(0, 0, 1.0) * Eigen::Isometry3d::Identity();  // face-on
  {
    RaycastCamera camera({leaf}, params);
    const RenderedFrame f = camera.Render(Eigen::Isometry3d::Identity());
    EXPECT_NEAR(f.depth.at<float>(24, 32 + 9), 1.0, 1e-6);  // x = 0.18: inside
    EXPECT_EQ(f.depth.at<float>(24, 32 + 11), 0.0f);          // x = 0.22: outside
    EXPECT_NEAR(f.depth.at<float>(24 + 4, 32), 1.0, 1e-6);    // y = 0.08: inside
    EXPECT_EQ(f.depth.at<float>(24 + 6, 32), 0.0f);           // y = 0.12: outside
    // From behind (the camera turned round, past the leaf): seen too.
    const Eigen::Isometry3d behind = Eigen::Translation3d(0, 0, 2.0) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY());
    EXPECT_NEAR(camera.Render(behind).depth.at<float>(24, 32), 1.0, 1e-6);
  }
  // Edge-on (its plane y = 0): unseen, but for the row of rays lying in its
  // plane (0/0: rounding decides).
  leaf.X_WP = Eigen::Translation3d(0, 0, 1.0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
  leaf.ooi = true;
  {
    RaycastCamera camera({leaf}, params);
    const cv::Mat mask = camera.Render(Eigen::Isometry3d::Identity()).ooi_mask;
    EXPECT_EQ(cv::countNonZero(mask) - cv::countNonZero(mask.row(24)), 0);
  }
}

// The analytic engine against the reference (Bullet's exact GJK ray test)
// on the vine scene, 256x144 and 640x360, from the start pose and from poses
// turned and moved about it. Measured here (2026-12-15): returns differ on
// at most 0.05 % of the pixels (silhouettes); the OOI label on at most
// 0.06 %, always because the analytic stalk is wider (Bullet thins it, as
// ThinShapesHaveTheirGeometricWidth shows); where both return, |Δz| has a
// median of 1.2e-7 m (Bullet's single precision) and a 99th percentile of
// 1.5 mm (its GJK tolerance on curved shapes); the colour differs by more
// than 8 levels on at most 0.9 % (normals at rims). The bounds below are
// those figures with a margin.
TEST(RaycastCamera, AnalyticEngineMatchesBullet) {
  const SceneDescription scene = LoadSceneFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
  const Eigen::Isometry3d start = CameraPose(RobotOf(scene), scene.start_joints);
  std::vector<Eigen::Isometry3d> poses;
  for (int k = 0; k < 4; ++k) {
    Eigen::Isometry3d X = start;
    X.rotate(Eigen::AngleAxisd(0.15 * k, Eigen::Vector3d(0.3, 1.0, 0.2).normalized()));
    X.translation() += Eigen::Vector3d(0.02 * k, -0.015 * k, 0.03 * k);
    poses.push_back(X);
  }
  for (const int stride : {5, 2}) {
    RaycastCameraParams params = scene.camera;
    params.stride = stride;
    RaycastCameraParams bullet_params = params;
    bullet_params.engine = RayEngine::kBullet;
    RaycastCamera analytic(scene.geometry, params), bullet(scene.geometry, bullet_params);
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const RenderedFrame a = analytic.Render(poses[k]), b = bullet.Render(poses[k]);
      ASSERT_EQ(a.bgr.size(), b.bgr.size());
      long pixels = 0, return_differs = 0, label_differs = 0, ooi_a = 0, ooi_b = 0, colour_differs = 0;
      std::vector<double> dz;  // over the pixels with a return in both
      for (int r = 0; r < a.bgr.rows; ++r) {
        for (int c = 0; c < a.bgr.cols; ++c) {
          ++pixels;
          const float za = a.depth.at<float>(r, c), zb = b.depth.at<float>(r, c);
          const bool label_a = a.ooi_mask.at<std::uint8_t>(r, c) != 0, label_b = b.ooi_mask.at<std::uint8_t>(r, c) != 0;
          ooi_a += label_a ? 1 : 0;
          ooi_b += label_b ? 1 : 0;
          label_differs += label_a != label_b ? 1 : 0;
          colour_differs += cv::norm(a.bgr.at<cv::Vec3b>(r, c), b.bgr.at<cv::Vec3b>(r, c), cv::NORM_INF) > 8 ? 1 : 0;
          if ((za > 0.0f) != (zb > 0.0f)) {
            ++return_differs;
          } else if (za > 0.0f) {
            dz.push_back(std::abs(static_cast<double>(za) - zb));
          }
        }
      }
      std::sort(dz.begin(), dz.end());
      auto quantile = [&](double q) { return dz[static_cast<std::size_t>(q * (dz.size() - 1))]; };
      const std::string what = "stride " + std::to_string(stride) + ", pose " + std::to_string(k);
      std::printf("%s: %ld px; return differs %ld, OOI %ld/%ld, label differs %ld, colour differs %ld; |dz| median "
                  "%.1e, 99%% %.1e, max %.1e m\n",
                  what.c_str(), pixels, return_differs, ooi_a, ooi_b, label_differs, colour_differs, quantile(0.5),
                  quantile(0.99), dz.back());
      ASSERT_GT(dz.size(), static_cast<std::size_t>(pixels / 4)) << what;  // the view is not empty
      EXPECT_LE(return_differs, pixels / 1000) << what;
      EXPECT_LE(label_differs, pixels / 1000) << what;
      EXPECT_GE(ooi_a, ooi_b) << what;
      EXPECT_LE(colour_differs, pixels / 50) << what;
      EXPECT_LE(quantile(0.5), 1e-6) << what;
      EXPECT_LE(quantile(0.99), 3e-3) << what;
    }
  }
}

}  // namespace
}  // namespace unveil
