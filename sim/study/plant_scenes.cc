#include "sim/study/plant_scenes.h"

#include <cmath>
#include <memory>

#include <Eigen/Geometry>

#include "sim/sphere_scenes.h"

namespace unveil {

SceneDescription PlantScene(const SceneDescription& base, const PlantSceneOptions& options, std::uint64_t seed) {
  PlantParams params;
  params.species = options.species;
  params.seed = seed;
  params.leaf_grid = options.leaf_grid;
  GeneratedPlant plant = GeneratePlant(params);
  SceneRandom random(seed ^ 0x5851F42D4C957F2DULL);
  const double yaw = options.species == PlantSpecies::kCapsicum ? random.Uniform(0.0, 2.0 * M_PI) : 0.0;
  const Eigen::Matrix3f R = Eigen::AngleAxisf(static_cast<float>(yaw), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  const Eigen::Vector3f t = base.roi_center_W.cast<float>();
  for (Eigen::Vector3f& v : plant.mesh.vertices_W) v = R * v + t;
  SceneDescription scene = base;
  scene.path = base.path + " (" + plant.mesh.name + ")";
  scene.geometry = SceneGeometry();
  scene.geometry.meshes.push_back(std::make_shared<const TriangleMesh>(std::move(plant.mesh)));
  scene.camera.engine = RayEngine::kEmbree;
  scene.start_joints = DrawStartPose(scene, options.start, seed).q;
  return scene;
}

}  // namespace unveil
