#pragma once
/// @file
/// A triangle mesh of a simulated scene (a plant, a fruit, a trellis post):
/// its vertices in the world frame, its triangles, and for each triangle a
/// material that gives the colour at a hit (a diffuse texture sampled at the
/// hit's texture coordinate, or a colour), the label (the OOI or not) and an
/// optional alpha cut: where the material's opacity is below 1/2 the surface
/// is not there and a ray goes on. Scene files load meshes with assimp
/// (sim/mesh_file.h); the procedural plants build them directly.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lib/loop/contact.h"
#include "sim/texture.h"

namespace unveil {

/// Where a material's opacity comes from.
enum class OpacitySource {
  kOpaque,             ///< no cut
  kDiffuseAlpha,       ///< the diffuse texture's alpha (OBJ, PNG leaves)
  kOpacityAlpha,       ///< the opacity texture's alpha (COLLADA A_ONE / A_ZERO)
  kOpacityLuminance,   ///< the opacity texture's luminance (COLLADA RGB_ONE / RGB_ZERO, OBJ map_d)
};

struct MeshMaterial {
  std::string name;
  Eigen::Vector3d color_rgb{0.5, 0.5, 0.5};  ///< the diffuse colour (without a diffuse texture)
  std::shared_ptr<const Texture> diffuse;    ///< the diffuse texture, or null
  std::shared_ptr<const Texture> opacity;    ///< the opacity texture, or null
  OpacitySource opacity_source{OpacitySource::kOpaque};
  bool opaque_at_zero{false};  ///< the opacity value is a transparency (A_ZERO, RGB_ZERO)
  bool ooi{false};             ///< part of the object of interest
  std::optional<ObjectClass> object_class;  ///< for the collision accounting; none: ClassOf()'s default

  bool cuts() const { return opacity_source != OpacitySource::kOpaque; }
  /// Whether the surface is there at texture coordinate uv (opacity ≥ 1/2).
  bool Opaque(const Eigen::Vector2f& uv) const;
  /// The colour at texture coordinate uv, each in [0, 1].
  Eigen::Vector3d ColorAt(const Eigen::Vector2f& uv) const;
};

/// The material's class for the collision accounting: the OOI's is kOoi;
/// else its own, if set; else a material with an alpha cut is a leaf (cut
/// quads are how plant models draw leaves) and any other rigid.
ObjectClass ClassOf(const MeshMaterial& material);

struct TriangleMesh {
  std::string name;  ///< the scene's name for it
  std::string path;  ///< the file it came from ("" when generated)
  std::vector<Eigen::Vector3f> vertices_W;            ///< m, world frame
  std::vector<Eigen::Vector2f> uv;                    ///< per vertex (empty: no texture coordinates)
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< vertex indices
  std::vector<std::uint32_t> material;                ///< per triangle, into materials
  std::vector<MeshMaterial> materials;

  /// The texture coordinate at barycentric (u, v) of triangle i: (1 − u − v)·uv0 + u·uv1 + v·uv2.
  Eigen::Vector2f UvAt(std::size_t i, float u, float v) const;
  /// The triangles' bounding box; false when there are none.
  bool Bounds(Eigen::Vector3f* lo, Eigen::Vector3f* hi) const;
};

/// Throws InputError naming the mesh: indices out of range, a non-finite
/// vertex, a material index out of range, a textured material on a mesh
/// without texture coordinates, a colour outside [0, 1].
void ValidateMesh(const TriangleMesh& mesh);

/// The mesh's OOI triangles alone (for the camera that judges an unveiling),
/// with the same vertices and materials.
TriangleMesh OoiPart(const TriangleMesh& mesh);

}  // namespace unveil
