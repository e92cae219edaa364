#pragma once
/// @file
/// Mesh files of a scene, read with assimp: COLLADA (.dae), OBJ with its MTL,
/// PLY and STL. The file's node transforms are applied (a COLLADA plant in
/// inches carries its 0.0254 in a node matrix), then its units (COLLADA's
/// <unit meter>), then its up axis (COLLADA's <up_axis>: the scene is Z up;
/// OBJ, PLY and STL have none and are taken as they are), then the scene's
/// scale and pose: p_W = X_WM · (scale · p_file).
///
/// Materials give the colour at a hit (the diffuse texture at the hit's
/// texture coordinate, or the diffuse colour) and the cut: the opacity
/// texture (COLLADA's <transparent> texture, OBJ's map_d) where there is
/// one, else the diffuse texture's alpha where it has one. An opacity
/// texture's value is its alpha when the file says so (COLLADA A_ONE, the
/// default, and A_ZERO; OBJ's map_d when the image has an alpha channel),
/// else its luminance (COLLADA RGB_ONE and RGB_ZERO; OBJ's map_d on a grey
/// image); COLLADA's *_ZERO modes make 0 opaque. Some exporters write
/// RGB_ZERO for a map whose white is the leaf: `invert_opacity` flips the
/// cut for such a file.
///
/// Labels: the whole mesh (`ooi`), or materials whose name matches a pattern
/// (an ECMAScript regular expression searched in the name), each rule with
/// an optional colour that replaces the material's colour and texture (the
/// cut stays). Rules apply in order; a later match overrides an earlier one.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sim/triangle_mesh.h"

namespace unveil {

struct MaterialRule {
  std::string pattern;
  std::optional<bool> ooi;
  std::optional<Eigen::Vector3d> color_rgb;
  std::optional<ObjectClass> object_class;
};

struct MeshFileOptions {
  std::string name;                                         ///< the scene's name for the mesh
  Eigen::Isometry3d X_WM{Eigen::Isometry3d::Identity()};    ///< the file's frame in the world
  double scale{1.0};                                        ///< after the file's own units
  bool ooi{false};                                          ///< every material is the OOI
  std::optional<ObjectClass> object_class;                  ///< every material's class (ClassOf())
  std::vector<MaterialRule> materials;
  bool invert_opacity{false};
};

/// Reads a mesh file. Throws InputError "PATH: mesh 'NAME': WHAT" for a file
/// assimp cannot read, a file without triangles, a missing or unreadable
/// texture (named, with the material), a pattern that is not a regular
/// expression or matches no material (the file's materials are listed).
TriangleMesh LoadMeshFile(const std::string& path, const MeshFileOptions& options);

}  // namespace unveil
