#include "sim/scene_geometry.h"

namespace unveil {

bool SceneGeometry::any_ooi() const {
  for (const Primitive& p : primitives) {
    if (p.ooi) return true;
  }
  for (const auto& mesh : meshes) {
    for (const std::uint32_t m : mesh->material) {
      if (mesh->materials[m].ooi) return true;
    }
  }
  return false;
}

SceneGeometry OoiPart(const SceneGeometry& geometry) {
  SceneGeometry part;
  for (const Primitive& p : geometry.primitives) {
    if (p.ooi) part.primitives.push_back(p);
  }
  for (const auto& mesh : geometry.meshes) {
    auto ooi = std::make_shared<TriangleMesh>(OoiPart(*mesh));
    if (!ooi->triangles.empty()) part.meshes.push_back(std::move(ooi));
  }
  return part;
}

}  // namespace unveil
