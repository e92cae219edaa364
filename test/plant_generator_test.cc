// The procedural plants: seeded, their OOI the one target at the origin, the
// leaves cut by their texture, and the OBJ + MTL + PNG they write read back
// by the mesh loader as the same plant.
#include "sim/plant_generator.h"

#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "sim/mesh_file.h"
#include "sim/raycast_camera.h"
#include "test/temp_path.h"

namespace unveil {
namespace {

PlantParams Params(PlantSpecies species, std::uint64_t seed, int leaf_grid = PlantParams().leaf_grid) {
  PlantParams p;
  p.species = species;
  p.seed = seed;
  p.leaf_grid = leaf_grid;
  return p;
}

std::size_t OoiTriangles(const TriangleMesh& mesh) {
  std::size_t n = 0;
  for (const std::uint32_t m : mesh.material) n += mesh.materials[m].ooi ? 1 : 0;
  return n;
}

class PlantGenerator : public ::testing::TestWithParam<PlantSpecies> {};

TEST_P(PlantGenerator, TheSameSeedGivesTheSamePlantAndAnotherAnother) {
  const GeneratedPlant a = GeneratePlant(Params(GetParam(), 5)), b = GeneratePlant(Params(GetParam(), 5));
  const GeneratedPlant c = GeneratePlant(Params(GetParam(), 6));
  ASSERT_EQ(a.mesh.vertices_W.size(), b.mesh.vertices_W.size());
  for (std::size_t i = 0; i < a.mesh.vertices_W.size(); ++i) ASSERT_EQ(a.mesh.vertices_W[i], b.mesh.vertices_W[i]);
  EXPECT_EQ(a.mesh.material, b.mesh.material);
  EXPECT_TRUE(a.mesh.vertices_W.size() != c.mesh.vertices_W.size() || a.mesh.vertices_W[100] != c.mesh.vertices_W[100]);
}

TEST_P(PlantGenerator, TheOoiIsOneTargetAtTheOrigin) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const GeneratedPlant plant = GeneratePlant(Params(GetParam(), seed));
    int ooi_materials = 0;
    for (const MeshMaterial& m : plant.mesh.materials) ooi_materials += m.ooi ? 1 : 0;
    EXPECT_EQ(ooi_materials, 1);
    EXPECT_GT(OoiTriangles(plant.mesh), 20u) << "seed " << seed;
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
    for (std::size_t t = 0; t < plant.mesh.triangles.size(); ++t) {
      if (!plant.mesh.materials[plant.mesh.material[t]].ooi) continue;
      for (const std::uint32_t k : plant.mesh.triangles[t]) {
        EXPECT_LE(plant.mesh.vertices_W[k].norm(), plant.ooi_radius) << "seed " << seed;
        lo = lo.cwiseMin(plant.mesh.vertices_W[k]);
        hi = hi.cwiseMax(plant.mesh.vertices_W[k]);
      }
    }
    EXPECT_LT((0.5f * (lo + hi)).norm(), 0.5f * static_cast<float>(plant.ooi_radius)) << "seed " << seed;
    EXPECT_GT(plant.leaves, 10);
    EXPECT_GE(plant.fruits, 1);
  }
}

// The leaves are cut: their texture has transparent and opaque texels, and
// rays through a leaf's transparent corner pass.
TEST_P(PlantGenerator, LeavesAreCutByTheirTexture) {
  const GeneratedPlant plant = GeneratePlant(Params(GetParam(), 3));
  const MeshMaterial* leaf = nullptr;
  for (const MeshMaterial& m : plant.mesh.materials) {
    if (m.name == "leaf") leaf = &m;
  }
  ASSERT_NE(leaf, nullptr);
  ASSERT_TRUE(leaf->cuts());
  EXPECT_FALSE(leaf->Opaque({0.02f, 0.98f}));  // a corner of the quad
  EXPECT_TRUE(leaf->Opaque({0.5f, 0.5f}));     // its middle
}

TEST_P(PlantGenerator, TheObjFilesReadBackAsThePlant) {
  const GeneratedPlant plant = GeneratePlant(Params(GetParam(), 2));
  const std::string dir = TempPath("unveil_plant");
  std::filesystem::create_directories(dir);
  SavePlantObj(plant.mesh, dir, "plant");
  MeshFileOptions options;
  options.name = "plant";
  options.materials.push_back({"^(frt_red|stalk_red)$", true, std::nullopt, std::nullopt});
  const TriangleMesh read = LoadMeshFile(dir + "/plant.obj", options);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(read.triangles.size(), plant.mesh.triangles.size());
  EXPECT_EQ(OoiTriangles(read), OoiTriangles(plant.mesh));
  Eigen::Vector3f lo0, hi0, lo1, hi1;
  ASSERT_TRUE(plant.mesh.Bounds(&lo0, &hi0) && read.Bounds(&lo1, &hi1));
  EXPECT_LT((lo0 - lo1).cwiseAbs().maxCoeff(), 2e-6f);
  EXPECT_LT((hi0 - hi1).cwiseAbs().maxCoeff(), 2e-6f);
  // The same picture through the camera (the textures, the cut, the labels).
  SceneGeometry original, loaded;
  original.meshes.push_back(std::make_shared<const TriangleMesh>(plant.mesh));
  loaded.meshes.push_back(std::make_shared<const TriangleMesh>(read));
  RaycastCameraParams camera;
  camera.engine = RayEngine::kEmbree;
  camera.stride = 4;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  X_WC.translation() = Eigen::Vector3d(-0.6, 0, 0.05);
  const RenderedFrame a = RaycastCamera(original, camera).Render(X_WC), b = RaycastCamera(loaded, camera).Render(X_WC);
  cv::Mat depth_difference;
  cv::absdiff(a.depth, b.depth, depth_difference);
  EXPECT_LT(cv::countNonZero(depth_difference > 1e-4), a.depth.total() / 500);
  EXPECT_LT(cv::countNonZero(a.ooi_mask != b.ooi_mask), 5);
  EXPECT_GT(cv::countNonZero(a.depth > 0), static_cast<int>(a.depth.total() / 20));
}

// The benchmarks' plant: a capsicum of 100k triangles and more.
TEST(PlantGeneratorSize, BenchmarkCapsicumHasAtLeast100kTriangles) {
  EXPECT_GE(GeneratePlant(Params(PlantSpecies::kCapsicum, 1, 8)).mesh.triangles.size(), 100000u);
}

INSTANTIATE_TEST_SUITE_P(Species, PlantGenerator, ::testing::Values(PlantSpecies::kCapsicum, PlantSpecies::kVine),
                         [](const auto& info) { return std::string(PlantSpeciesName(info.param)); });

}  // namespace
}  // namespace unveil

namespace unveil {
namespace {

// The same seed gives the same plant on every build (every compiler): the
// plants of seed 1 as this project's figures show them. (An expression
// with two draws would differ between GCC and clang, which evaluate a
// call's arguments in other orders.)
TEST(PlantGeneratorBuilds, SeedOneIsThePlantOfTheFigures) {
  struct Expected {
    PlantSpecies species;
    std::size_t triangles;
    int leaves, fruits;
    Eigen::Vector3f lo, hi;  // mm
  };
  const Expected expected[] = {
      {PlantSpecies::kCapsicum, 69200, 374, 26, {-282, -319, -356}, {358, 236, 372}},
      {PlantSpecies::kVine, 20160, 30, 4, {-275, -515, -160}, {279, 685, 296}},
  };
  for (const Expected& e : expected) {
    const GeneratedPlant plant = GeneratePlant(Params(e.species, 1));
    Eigen::Vector3f lo, hi;
    ASSERT_TRUE(plant.mesh.Bounds(&lo, &hi));
    std::printf("%s: %zu triangles, %d leaves, %d fruits, bounds [%.0f %.0f %.0f] [%.0f %.0f %.0f] mm\n",
                PlantSpeciesName(e.species), plant.mesh.triangles.size(), plant.leaves, plant.fruits, 1e3f * lo.x(),
                1e3f * lo.y(), 1e3f * lo.z(), 1e3f * hi.x(), 1e3f * hi.y(), 1e3f * hi.z());
    EXPECT_EQ(plant.mesh.triangles.size(), e.triangles);
    EXPECT_EQ(plant.leaves, e.leaves);
    EXPECT_EQ(plant.fruits, e.fruits);
    EXPECT_LT((1e3f * lo - e.lo).cwiseAbs().maxCoeff(), 1.0f);  // (the printed figures are rounded)
    EXPECT_LT((1e3f * hi - e.hi).cwiseAbs().maxCoeff(), 1.0f);
  }
}

}  // namespace
}  // namespace unveil
