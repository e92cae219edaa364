// Loading and setting up a scene is linear in its size: a scene of 10^5
// primitives and one of a 10^6-triangle mesh against a budget measured in
// the same run on scenes 10 times smaller. The cost is the CPU time of the
// process and of its finished children (the mesh reader runs in one:
// sim/assimp_import.h) over LoadSceneFile() and the camera's set-up (its
// scene's engine: analytic for primitives, Embree for the mesh), the
// smallest of a few repetitions. Linear is a ratio of 10; the budget is
// kSlack times that, far below the 100 of a quadratic step. The large
// scenes' files are long steps (kLongLoadBytes): their reading is reported.
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/raycast_camera.h"
#include "sim/scene_file.h"
#include "test/temp_path.h"

namespace unveil {
namespace {

namespace fs = std::filesystem;

constexpr double kSlack = 2.5;  // the budget: 10x the small scene's cost, times this

// The scene file's head: the vine's robot and camera (data/scenes/vine.yaml).
const char kHead[] =
    "roi: {center: [0.600, -0.050, 0.300], radius: 0.5}\n"
    "robot:\n"
    "  start_joints: [-103.419, -95.370, 96.100, -25.386, -155.383, 157.350]\n"
    "camera: {mount: {position: [0, 0.05, 0.02], rpy: [0, 0, 0]}, stride: 5}\n";

double CpuSeconds() {
  double total = 0.0;
  for (const int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    rusage usage{};
    getrusage(who, &usage);
    total += static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
             1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  }
  return total;
}

class SceneScaling : public ::testing::Test {
 protected:
  void SetUp() override { fs::create_directories(dir_); }
  void TearDown() override { fs::remove_all(dir_); }

  // A scene of n spheres of 5 mm on a 3D grid around the ROI, the first the OOI.
  std::string SphereScene(int n) const {
    const std::string path = dir_ + "/spheres_" + std::to_string(n) + ".yaml";
    std::ofstream out(path);
    out << kHead << "primitives:\n";
    const int side = static_cast<int>(std::ceil(std::cbrt(n)));
    for (int i = 0; i < n; ++i) {
      const double x = 0.4 + 0.4 * (i % side) / side, y = -0.25 + 0.4 * (i / side % side) / side,
                   z = 0.1 + 0.4 * (i / side / side) / side;
      out << "  - {name: s" << i << ", shape: sphere, position: [" << x << ", " << y << ", " << z
          << "], radius: 0.005, color: [0.2, 0.5, 0.1]" << (i == 0 ? ", ooi: true" : "") << "}\n";
    }
    return path;
  }

  // A scene of one binary PLY of about `triangles` triangles (a wavy sheet
  // of k x k quads, two triangles each), the whole mesh the OOI.
  std::string MeshScene(int triangles) const {
    const int k = static_cast<int>(std::sqrt(triangles / 2.0));
    const std::string stem = "sheet_" + std::to_string(triangles);
    {
      std::ofstream ply(dir_ + "/" + stem + ".ply", std::ios::binary);
      const int vertices = (k + 1) * (k + 1);
      ply << "ply\nformat binary_little_endian 1.0\nelement vertex " << vertices
          << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << 2 * k * k
          << "\nproperty list uchar int vertex_indices\nend_header\n";
      for (int v = 0; v < vertices; ++v) {
        const float u = static_cast<float>(v % (k + 1)) / static_cast<float>(k);
        const float w = static_cast<float>(v / (k + 1)) / static_cast<float>(k);
        const float xyz[3] = {0.2f * u, 0.2f * w, 0.01f * std::sin(40.0f * u) * std::cos(40.0f * w)};
        ply.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
      }
      for (int r = 0; r < k; ++r) {
        for (int c = 0; c < k; ++c) {
          const std::int32_t a = r * (k + 1) + c, b = a + 1, d = a + k + 1, e = d + 1;
          const std::array<std::int32_t, 3> pair[2] = {{a, b, e}, {a, e, d}};
          for (const auto& t : pair) {
            const unsigned char three = 3;
            ply.write(reinterpret_cast<const char*>(&three), 1);
            ply.write(reinterpret_cast<const char*>(t.data()), sizeof t);
          }
        }
      }
    }
    const std::string path = dir_ + "/" + stem + ".yaml";
    std::ofstream(path) << kHead << "meshes:\n  - {name: sheet, file: " << stem
                        << ".ply, position: [0.5, -0.15, 0.3], rpy: [0, 90, 0], ooi: true}\n";
    return path;
  }

  // The smallest CPU time of `repetitions` loads and camera set-ups of the
  // scene; the lines its load reported, the first time.
  static double SetUpCost(const std::string& path, int repetitions, std::size_t* size,
                          std::vector<std::string>* reported) {
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < repetitions; ++r) {
      const double start = CpuSeconds();
      const SceneDescription scene =
          LoadSceneFile(path, [&](const std::string& line) { if (r == 0) reported->push_back(line); });
      const RaycastCamera camera(scene.geometry, scene.camera);
      best = std::min(best, CpuSeconds() - start);
      *size = scene.geometry.primitives.size();
      for (const auto& mesh : scene.geometry.meshes) *size += mesh->triangles.size();
    }
    return best;
  }

  // The set-up of `large` against `small`'s; `large` reports the lines
  // `expected` (in order, each line containing its string), `small` none.
  static void ExpectLinear(const std::string& small, const std::string& large, const char* what,
                           const std::vector<std::string>& expected) {
    std::size_t n_small = 0, n_large = 0;
    std::vector<std::string> small_lines, large_lines;
    const double t_small = SetUpCost(small, 3, &n_small, &small_lines);
    const double t_large = SetUpCost(large, 1, &n_large, &large_lines);
    EXPECT_TRUE(small_lines.empty()) << small_lines.front();
    ASSERT_EQ(large_lines.size(), expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) {
      std::printf("reported: %s\n", large_lines[k].c_str());
      EXPECT_NE(large_lines[k].find(expected[k]), std::string::npos) << large_lines[k] << " lacks " << expected[k];
    }
    const double ratio = t_large / t_small;
    std::printf("%s: %zu in %.3f s, %zu in %.3f s: %.1f times the cost for %.1f times the size\n", what, n_small,
                t_small, n_large, t_large, ratio, static_cast<double>(n_large) / static_cast<double>(n_small));
    EXPECT_GE(n_large, 9 * n_small);
    EXPECT_LE(ratio, kSlack * static_cast<double>(n_large) / static_cast<double>(n_small)) << what;
  }

  const std::string dir_ = TempPath("unveil_scene_scaling");
};

TEST_F(SceneScaling, PrimitivesLoadInLinearTime) {
  ExpectLinear(SphereScene(10'000), SphereScene(100'000), "primitives",
               {"reading the scene " + dir_ + "/spheres_100000.yaml (", "spheres_100000.yaml: 100000 primitives"});
}

TEST_F(SceneScaling, TrianglesLoadInLinearTime) {
  ExpectLinear(MeshScene(100'000), MeshScene(1'000'000), "triangles",
               {"meshes[0] 'sheet': reading " + dir_ + "/sheet_1000000.ply (", "meshes[0] 'sheet': 999698 triangles"});
}

}  // namespace
}  // namespace unveil
