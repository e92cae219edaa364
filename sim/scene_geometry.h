#pragma once
/// @file
/// What a simulated camera sees: the scene's primitives and triangle meshes.

#include <memory>
#include <utility>
#include <vector>

#include "sim/primitive.h"
#include "sim/triangle_mesh.h"

namespace unveil {

struct SceneGeometry {
  SceneGeometry() = default;
  /// A scene of primitives alone (the analytic scenes and most tests).
  explicit SceneGeometry(std::vector<Primitive> primitives_in) : primitives(std::move(primitives_in)) {}

  std::vector<Primitive> primitives;
  std::vector<std::shared_ptr<const TriangleMesh>> meshes;

  std::size_t triangles() const {
    std::size_t n = 0;
    for (const auto& mesh : meshes) n += mesh->triangles.size();
    return n;
  }
  bool any_ooi() const;
};

/// The OOI alone: its primitives and its meshes' OOI triangles (the camera
/// that judges an unveiling).
SceneGeometry OoiPart(const SceneGeometry& geometry);

}  // namespace unveil
