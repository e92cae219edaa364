// Mesh files (a scene's meshes): the first byte picks the format (COLLADA,
// OBJ, PLY, STL), the rest is three parts (fuzz_input.h's separator): the
// mesh file, the OBJ's material library (plant.mtl) and a texture
// (leaf.png), in a folder of the process's own. A mesh that loads is
// labelled by a pattern, recoloured, built into an Embree scene and hit by
// rays through its bounds (the texture and alpha lookups at its texture
// coordinates).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include "sim/embree_scene.h"
#include "sim/mesh_file.h"
#include "test/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace unveil;
  if (size == 0) return 0;
  const char* extensions[4] = {"dae", "obj", "ply", "stl"};
  const std::string folder = fuzz::InputPath("mesh");
  std::filesystem::create_directories(folder);
  const std::vector<std::string> parts = fuzz::SplitInput(data + 1, size - 1, 3);
  const std::string path = folder + "/plant." + extensions[data[0] % 4];
  const char* names[3] = {nullptr, "plant.mtl", "leaf.png"};
  for (int i = 0; i < 3; ++i) {
    const std::string file = i == 0 ? path : folder + "/" + names[i];
    std::ofstream(file, std::ios::binary | std::ios::trunc) << parts[static_cast<std::size_t>(i)];
  }
  fuzz::ParseFile(path, [](const std::string& file) {
    MeshFileOptions options;
    options.name = "plant";
    options.ooi = true;
    options.materials.push_back({"leaf", false, Eigen::Vector3d(0.1, 0.6, 0.1), std::nullopt});
    TriangleMesh mesh;
    try {
      mesh = LoadMeshFile(file, options);
    } catch (const InputError& e) {
      // (no material named "leaf": the file again without the rule)
      if (std::string(e.what()).find("matches none") == std::string::npos) throw;
      options.materials.clear();
      mesh = LoadMeshFile(file, options);
    }
    Eigen::Vector3f lo, hi;
    if (!mesh.Bounds(&lo, &hi)) std::abort();  // (a mesh without triangles is refused)
    SceneGeometry geometry;
    geometry.meshes.push_back(std::make_shared<const TriangleMesh>(std::move(mesh)));
    const EmbreeScene scene(geometry);
    const Eigen::Vector3d centre = (0.5f * (lo + hi)).cast<double>();
    const double reach = (hi - lo).cast<double>().norm() + 1.0;
    for (int k = 0; k < 64; ++k) {
      const Eigen::Vector3d o = centre + reach * Eigen::Vector3d(std::cos(0.1 * k), std::sin(0.1 * k), 0.3);
      const auto hit = scene.Intersect(o, centre - o, 2.0);
      if (hit && !(hit->t >= 0.0 && hit->t <= 2.0 && hit->color_rgb.allFinite())) std::abort();
    }
  });
  std::filesystem::remove_all(folder);
  return 0;
}
