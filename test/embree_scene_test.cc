// The Embree scene against references: its triangle hits against a
// brute-force Möller–Trumbore test in double precision, its alpha cut
// texel by texel on a quad, and its primitives against the analytic engine.
#include "sim/embree_scene.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "sim/raycast_camera.h"
#include "sim/scene_file.h"

namespace unveil {
namespace {

// Möller–Trumbore in double: t and the barycentrics (u, v) of the ray o + t·d
// with triangle (a, b, c), or false.
bool MollerTrumbore(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                    const Eigen::Vector3d& b, const Eigen::Vector3d& c, double* t, double* u, double* v) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return false;
  const Eigen::Vector3d s = o - a;
  *u = s.dot(p) / det;
  const Eigen::Vector3d q = s.cross(e1);
  *v = d.dot(q) / det;
  *t = e2.dot(q) / det;
  return *u >= 0.0 && *v >= 0.0 && *u + *v <= 1.0;
}

std::shared_ptr<TriangleMesh> RandomSoup(int n, std::mt19937* rng) {
  std::uniform_real_distribution<double> centre(-0.5, 0.5), offset(-0.08, 0.08);
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->name = "soup";
  mesh->materials.emplace_back();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d c(centre(*rng), centre(*rng), centre(*rng) + 1.0);
    const auto first = static_cast<std::uint32_t>(mesh->vertices_W.size());
    for (int k = 0; k < 3; ++k) {
      mesh->vertices_W.push_back((c + Eigen::Vector3d(offset(*rng), offset(*rng), offset(*rng))).cast<float>());
    }
    mesh->triangles.push_back({first, first + 1, first + 2});
    mesh->material.push_back(0);
  }
  return mesh;
}

TEST(EmbreeScene, TriangleHitsEqualBruteForce) {
  std::mt19937 rng(7);
  const auto mesh = RandomSoup(2000, &rng);
  SceneGeometry geometry;
  geometry.meshes.push_back(mesh);
  const EmbreeScene scene(geometry);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int hits = 0, misses = 0, ambiguous = 0, compared = 0;
  double worst = 0.0;
  for (int r = 0; r < 20000; ++r) {
    const Eigen::Vector3d o(0.3 * unit(rng), 0.3 * unit(rng), 0.3 * unit(rng) - 0.2);
    const Eigen::Vector3d d = Eigen::Vector3d(0.6 * unit(rng), 0.6 * unit(rng), 1.0).normalized();
    const double t_max = 3.0;
    // The brute force: the nearest and the second nearest hit, and how near
    // the nearest's point is to its triangle's edges.
    double best = std::numeric_limits<double>::infinity(), second = best, edge = 1.0;
    std::uint32_t best_triangle = 0;
    for (std::size_t i = 0; i < mesh->triangles.size(); ++i) {
      const auto& tri = mesh->triangles[i];
      double t, u, v;
      if (!MollerTrumbore(o, d, mesh->vertices_W[tri[0]].cast<double>(), mesh->vertices_W[tri[1]].cast<double>(),
                          mesh->vertices_W[tri[2]].cast<double>(), &t, &u, &v) ||
          t < 0.0 || t > t_max) {
        continue;
      }
      if (t < best) {
        second = best;
        best = t;
        best_triangle = static_cast<std::uint32_t>(i);
        edge = std::min({u, v, 1.0 - u - v});
      } else if (t < second) {
        second = t;
      }
    }
    const auto hit = scene.Intersect(o, d, t_max);
    // A ray through an edge, or two surfaces within 1 µm: either answer is right.
    if (edge < 1e-5 || second - best < 1e-6) {
      ++ambiguous;
      continue;
    }
    ++compared;
    if (!std::isfinite(best)) {
      EXPECT_FALSE(hit) << "ray " << r << " hits triangle " << hit->triangle << " at " << hit->t;
      ++misses;
      continue;
    }
    ++hits;
    ASSERT_TRUE(hit) << "ray " << r << " misses; brute force: triangle " << best_triangle << " at " << best;
    EXPECT_EQ(hit->triangle, best_triangle) << "ray " << r;
    EXPECT_EQ(hit->mesh, 0);
    EXPECT_LT(std::abs(hit->t - best), 1e-6) << "ray " << r;
    worst = std::max(worst, std::abs(hit->t - best));
  }
  EXPECT_GT(hits, 2000);
  EXPECT_GT(misses, 2000);
  EXPECT_LT(ambiguous, 200);
  std::printf("%d rays compared (%d hits, %d misses), %d at an edge; worst |dt| %.3g m\n", compared, hits, misses,
              ambiguous, worst);
}

// A unit quad in the plane z = 1, texture coordinates (x, y), cut by an
// 8 x 8 checkerboard alpha texture: a ray hits exactly where its texel is
// opaque, up to 1 % of a texel from each texel's edge.
TEST(EmbreeScene, AlphaCutIsExactOnAQuad) {
  auto texture = std::make_shared<Texture>();
  texture->width = texture->height = 8;
  for (int row = 0; row < 8; ++row) {
    for (int col = 0; col < 8; ++col) {
      const bool opaque = (row + col) % 2 == 0;
      for (const std::uint8_t b : {200, 100, 50}) texture->rgba.push_back(b);
      texture->rgba.push_back(opaque ? 255 : 0);
    }
  }
  texture->has_alpha = true;
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->name = "quad";
  mesh->vertices_W = {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  mesh->uv = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  mesh->triangles = {{0, 1, 2}, {0, 2, 3}};
  mesh->material = {0, 0};
  MeshMaterial leaf;
  leaf.name = "leaf";
  leaf.diffuse = texture;
  leaf.opacity_source = OpacitySource::kDiffuseAlpha;
  mesh->materials = {leaf};
  SceneGeometry geometry;
  geometry.meshes.push_back(mesh);
  const EmbreeScene scene(geometry);
  int checked = 0;
  for (int row = 0; row < 8; ++row) {      // texture rows, 0 at the top (y = 1)
    for (int col = 0; col < 8; ++col) {
      const bool opaque = (row + col) % 2 == 0;
      for (const double fx : {0.01, 0.5, 0.99}) {
        for (const double fy : {0.01, 0.5, 0.99}) {
          const double x = (col + fx) / 8.0, y = 1.0 - (row + fy) / 8.0;
          const auto hit = scene.Intersect(Eigen::Vector3d(x, y, 0), Eigen::Vector3d::UnitZ(), 3.0);
          EXPECT_EQ(hit.has_value(), opaque) << "texel (" << col << ", " << row << ") at (" << x << ", " << y << ")";
          if (hit) {
            EXPECT_NEAR(hit->t, 1.0, 1e-12);
            EXPECT_NEAR(hit->color_rgb.x(), 200.0 / 255.0, 1e-12);
          }
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 8 * 8 * 9);
}

// A scene of primitives renders the same through Embree as through the
// analytic engine: the same exact intersections, found through another tree.
TEST(EmbreeScene, PrimitivesRenderAsTheAnalyticEngine) {
  const SceneDescription scene = LoadSceneFile(UNVEIL_DATA_DIR "/scenes/vine.yaml");
  for (const int stride : {5, 2}) {
    const std::string name = "vine.yaml, stride " + std::to_string(stride);
    RaycastCameraParams params = scene.camera;
    params.stride = stride;
    params.engine = RayEngine::kAnalytic;
    RaycastCamera analytic(scene.geometry, params);
    params.engine = RayEngine::kEmbree;
    RaycastCamera embree(scene.geometry, params);
    const Eigen::Isometry3d X_WC = CameraPose(RobotOf(scene), scene.start_joints);
    const RenderedFrame a = analytic.Render(X_WC), e = embree.Render(X_WC);
    ASSERT_EQ(a.depth.size(), e.depth.size());
    int differing = 0, returns = 0;
    for (int r = 0; r < a.depth.rows; ++r) {
      for (int c = 0; c < a.depth.cols; ++c) {
        returns += a.depth.at<float>(r, c) > 0.0f ? 1 : 0;
        differing += std::abs(a.depth.at<float>(r, c) - e.depth.at<float>(r, c)) > 1e-6f ||
                     a.ooi_mask.at<std::uint8_t>(r, c) != e.ooi_mask.at<std::uint8_t>(r, c) ||
                     a.bgr.at<cv::Vec3b>(r, c) != e.bgr.at<cv::Vec3b>(r, c);
      }
    }
    EXPECT_GT(returns, a.depth.rows * a.depth.cols / 10) << name;
    EXPECT_EQ(differing, 0) << name;
    EXPECT_EQ(cv::countNonZero(a.ooi_mask), cv::countNonZero(e.ooi_mask)) << name;
  }
}

}  // namespace
}  // namespace unveil
