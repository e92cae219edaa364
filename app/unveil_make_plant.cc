/// unveil-make-plant: writes one of unveil's procedural plants
/// (sim/plant_generator.h) as OBJ + MTL + PNG textures, for a mesh viewer or
/// a scene file's `meshes:` (sim/mesh_file.h), and optionally a picture of
/// it as the simulated camera renders it.

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "app/cli.h"
#include "sim/plant_generator.h"
#include "sim/raycast_camera.h"

namespace {

struct Flags {
  std::string species{"capsicum"};
  long long seed{1};
  int leaf_grid{unveil::PlantParams().leaf_grid};
  std::string out;
  std::optional<std::string> stem;
  bool picture{false};
};

int Run(const Flags& flags) {
  const auto species = unveil::ParsePlantSpecies(flags.species);
  UNVEIL_THROW_UNLESS(species, "--species must be capsicum or vine, got '" << flags.species << "'");
  UNVEIL_THROW_UNLESS(flags.seed >= 0, "--seed must be >= 0, got " << flags.seed);
  unveil::PlantParams params;
  params.species = *species;
  params.seed = static_cast<std::uint64_t>(flags.seed);
  params.leaf_grid = flags.leaf_grid;
  const unveil::GeneratedPlant plant = unveil::GeneratePlant(params);
  const std::string stem = flags.stem.value_or(plant.mesh.name);
  std::filesystem::create_directories(flags.out);
  unveil::SavePlantObj(plant.mesh, flags.out, stem);
  std::printf("%s/%s.obj: %zu triangles, %d leaves, %d %s; the OOI (material %s) at the origin, radius %.3f m\n",
              flags.out.c_str(), stem.c_str(), plant.mesh.triangles.size(), plant.leaves, plant.fruits,
              *species == unveil::PlantSpecies::kVine ? "clusters" : "fruits",
              *species == unveil::PlantSpecies::kVine ? "stalk_red" : "frt_red", plant.ooi_radius);
  if (flags.picture) {
    // From 0.7 m along −x, level with the OOI, as the study's cameras look at it.
    unveil::SceneGeometry geometry;
    geometry.meshes.push_back(std::make_shared<const unveil::TriangleMesh>(plant.mesh));
    unveil::RaycastCameraParams camera;
    camera.engine = unveil::RayEngine::kEmbree;
    camera.stride = 2;
    Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
    X_WC.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // camera z along world +x, image up = world z
    X_WC.translation() = Eigen::Vector3d(-0.7, 0, 0.05);
    const unveil::RenderedFrame frame = unveil::RaycastCamera(geometry, camera).Render(X_WC);
    const unveil::RenderedFrame alone = unveil::RaycastCamera(unveil::OoiPart(geometry), camera).Render(X_WC);
    const std::string path = flags.out + "/" + stem + "_view.png";
    UNVEIL_THROW_UNLESS(cv::imwrite(path, frame.bgr), path << ": cannot write the picture");
    std::printf("%s: the camera's view from 0.7 m; the OOI shows %d of its %d pixels\n", path.c_str(),
                cv::countNonZero(frame.ooi_mask), cv::countNonZero(alone.ooi_mask));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"unveil-make-plant: one of unveil's procedural plants as OBJ + MTL + PNG (sim/plant_generator.h)"};
  Flags flags;
  app.add_option("--species", flags.species, "capsicum (red fruit) or vine (grape clusters, the red-tubed stalk)")
      ->capture_default_str();
  app.add_option("--seed", flags.seed, "the plant's seed")->capture_default_str();
  app.add_option("--leaf-grid", flags.leaf_grid, "quads across a leaf (twice as many along it)")
      ->capture_default_str();
  app.add_option("--out", flags.out, "the folder to write into")->required();
  app.add_option("--stem", flags.stem, "the files' name (default SPECIES_SEED)");
  app.add_flag("--picture", flags.picture, "also write STEM_view.png, the simulated camera's view of it");
  return unveil::RunCli("unveil-make-plant", app, argc, argv, [&flags]() { return Run(flags); });
}
