#pragma once
/// @file
/// A Bullet collision world holding a scene's solid primitives, queried by
/// ray casts: the occlusion test of the paper's study, and (later) the
/// depth-camera renderer. Not thread-safe: Debian's Bullet 3.24 is built
/// without BT_THREADSAFE, so each thread owns its own SceneWorld.

#include <memory>
#include <optional>

#include <Eigen/Core>

#include "sim/primitive.h"
#include "sim/triangle_mesh.h"

namespace unveil {

/// The first surface a ray meets.
struct RayHit {
  double fraction{0.0};  ///< along the segment, in [0, 1]
  Eigen::Vector3d point_W{Eigen::Vector3d::Zero()};
  Eigen::Vector3d normal_W{Eigen::Vector3d::Zero()};
  int body{-1};  ///< index returned by the Add*() call
  int triangle{-1};  ///< a mesh body's triangle, else −1
  float u{0.0f}, v{0.0f};  ///< its barycentric coordinates (TriangleMesh::UvAt())
};

class SceneWorld {
 public:
  SceneWorld();
  ~SceneWorld();
  SceneWorld(const SceneWorld&) = delete;
  SceneWorld& operator=(const SceneWorld&) = delete;

  /// Adds a solid sphere; returns its body index. Throws InputError unless
  /// radius > 0 and the centre is finite.
  int AddSphere(const Eigen::Vector3d& center_W, double radius);

  /// Adds any primitive (see PrimitiveShape); returns its body index.
  /// Throws InputError for a bad primitive.
  int AddPrimitive(const Primitive& primitive);

  /// Adds a triangle mesh (a btBvhTriangleMeshShape over the mesh's own
  /// arrays, which `mesh` keeps alive); returns its body index. Rays pass
  /// through its alpha cut: a hit where the material is transparent is
  /// skipped and the ray goes on. Throws InputError for a bad mesh.
  int AddMesh(std::shared_ptr<const TriangleMesh> mesh);

  int num_bodies() const;

  /// Bullet's default ray test against convex shapes (subsimplex convex
  /// cast) is off by up to 1 cm at oblique incidence (measured: a box face
  /// at 0.98 m, rays up to 20° off its normal); the GJK convex cast is exact
  /// to 1e-7 m. The platform notes measured GJK 3x slower on boxes, spheres
  /// and capsules; on the vine scene the camera with it costs about the same
  /// as the default cast (unveil-camera-benchmark). The camera uses it; the
  /// study's occlusion tests keep the default (its calibration was measured so).
  void SetExactRayCasts(bool exact) { exact_rays_ = exact; }

  /// The first hit on the segment from → to, if any. A segment that starts
  /// inside a body hits it at fraction 0 (the camera is inside a solid).
  std::optional<RayHit> CastRay(const Eigen::Vector3d& from_W,
                                const Eigen::Vector3d& to_W) const;

  /// True when a body lies between `from_W` and `to_W`, or contains `from_W`.
  bool IsSegmentBlocked(const Eigen::Vector3d& from_W,
                        const Eigen::Vector3d& to_W) const;

 private:
  bool exact_rays_{false};
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace unveil
