#include "sim/triangle_mesh.h"

#include <cmath>

#include "lib/common/check.h"

namespace unveil {

ObjectClass ClassOf(const MeshMaterial& m) {
  if (m.ooi) return ObjectClass::kOoi;
  if (m.object_class) return *m.object_class;
  return m.cuts() ? ObjectClass::kLeaf : ObjectClass::kRigid;
}

bool MeshMaterial::Opaque(const Eigen::Vector2f& uv) const {
  const std::uint8_t* texel = nullptr;
  switch (opacity_source) {
    case OpacitySource::kOpaque:
      return true;
    case OpacitySource::kDiffuseAlpha:
      texel = diffuse->At(uv);
      return texel[3] >= 128;
    case OpacitySource::kOpacityAlpha:
      texel = opacity->At(uv);
      return (texel[3] >= 128) != opaque_at_zero;
    case OpacitySource::kOpacityLuminance: {
      texel = opacity->At(uv);
      // ITU-R BT.709 luminance, as COLLADA's RGB modes define it; ≥ 1/2 of 255.
      const double luminance = 0.212671 * texel[0] + 0.715160 * texel[1] + 0.072169 * texel[2];
      return (luminance >= 127.5) != opaque_at_zero;
    }
  }
  return true;
}

Eigen::Vector3d MeshMaterial::ColorAt(const Eigen::Vector2f& uv) const {
  if (!diffuse) return color_rgb;
  const std::uint8_t* texel = diffuse->At(uv);
  return Eigen::Vector3d(texel[0], texel[1], texel[2]) / 255.0;
}

Eigen::Vector2f TriangleMesh::UvAt(std::size_t i, float u, float v) const {
  if (uv.empty()) return Eigen::Vector2f::Zero();
  const auto& t = triangles[i];
  return (1.0f - u - v) * uv[t[0]] + u * uv[t[1]] + v * uv[t[2]];
}

bool TriangleMesh::Bounds(Eigen::Vector3f* lo, Eigen::Vector3f* hi) const {
  if (triangles.empty()) return false;
  *lo = Eigen::Vector3f::Constant(INFINITY);
  *hi = Eigen::Vector3f::Constant(-INFINITY);
  for (const auto& t : triangles) {
    for (const std::uint32_t k : t) {
      *lo = lo->cwiseMin(vertices_W[k]);
      *hi = hi->cwiseMax(vertices_W[k]);
    }
  }
  return true;
}

void ValidateMesh(const TriangleMesh& mesh) {
  const std::string who = "mesh '" + mesh.name + "'";
  UNVEIL_THROW_UNLESS(!mesh.triangles.empty(), who << ": has no triangles");
  UNVEIL_THROW_UNLESS(mesh.uv.empty() || mesh.uv.size() == mesh.vertices_W.size(),
                      who << ": " << mesh.uv.size() << " texture coordinates for " << mesh.vertices_W.size()
                          << " vertices");
  UNVEIL_THROW_UNLESS(mesh.material.size() == mesh.triangles.size(),
                      who << ": " << mesh.material.size() << " material indices for " << mesh.triangles.size()
                          << " triangles");
  for (std::size_t i = 0; i < mesh.vertices_W.size(); ++i) {
    UNVEIL_THROW_UNLESS(mesh.vertices_W[i].allFinite() && mesh.vertices_W[i].cwiseAbs().maxCoeff() <= 1000.0f,
                        who << ": vertex " << i << " must be finite and within 1 km, got "
                            << mesh.vertices_W[i].transpose());
  }
  for (std::size_t i = 0; i < mesh.uv.size(); ++i) {
    UNVEIL_THROW_UNLESS(mesh.uv[i].allFinite(), who << ": texture coordinate " << i << " must be finite, got "
                                                    << mesh.uv[i].transpose());
  }
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (const std::uint32_t k : mesh.triangles[i]) {
      UNVEIL_THROW_UNLESS(k < mesh.vertices_W.size(), who << ": triangle " << i << " names vertex " << k << " of "
                                                          << mesh.vertices_W.size());
    }
    UNVEIL_THROW_UNLESS(mesh.material[i] < mesh.materials.size(),
                        who << ": triangle " << i << " names material " << mesh.material[i] << " of "
                            << mesh.materials.size());
  }
  for (const MeshMaterial& m : mesh.materials) {
    const std::string what = who + ": material '" + m.name + "'";
    UNVEIL_THROW_UNLESS((m.color_rgb.array() >= 0.0).all() && (m.color_rgb.array() <= 1.0).all(),
                        what << ": colour components must be in [0, 1], got " << m.color_rgb.transpose());
    UNVEIL_THROW_UNLESS(!(m.diffuse || m.opacity) || !mesh.uv.empty(),
                        what << ": has a texture but the mesh has no texture coordinates");
    UNVEIL_THROW_UNLESS(m.opacity_source != OpacitySource::kDiffuseAlpha || m.diffuse,
                        what << ": its cut is the diffuse texture's alpha, but it has no diffuse texture");
    UNVEIL_THROW_UNLESS((m.opacity_source != OpacitySource::kOpacityAlpha &&
                         m.opacity_source != OpacitySource::kOpacityLuminance) || m.opacity,
                        what << ": its cut is an opacity texture, but it has none");
    for (const Texture* t : {m.diffuse.get(), m.opacity.get()}) {
      UNVEIL_THROW_UNLESS(!t || (t->width > 0 && t->height > 0 &&
                                 t->rgba.size() == static_cast<std::size_t>(t->width) *
                                                       static_cast<std::size_t>(t->height) * 4),
                          what << ": texture '" << (t ? t->path : "") << "' is empty or malformed");
    }
  }
}

TriangleMesh OoiPart(const TriangleMesh& mesh) {
  TriangleMesh part;
  part.name = mesh.name;
  part.path = mesh.path;
  part.vertices_W = mesh.vertices_W;
  part.uv = mesh.uv;
  part.materials = mesh.materials;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (!mesh.materials[mesh.material[i]].ooi) continue;
    part.triangles.push_back(mesh.triangles[i]);
    part.material.push_back(mesh.material[i]);
  }
  return part;
}

}  // namespace unveil
