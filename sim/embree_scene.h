#pragma once
/// @file
/// A scene's primitives and triangle meshes in one Intel Embree scene, for
/// the camera's rays: the meshes as Embree triangles (single precision, the
/// hit distance then refined in double on the hit triangle's plane), their
/// alpha cut in Embree's intersection filter (a hit where the material is
/// transparent is rejected and the ray goes on), and the primitives as
/// Embree user geometry intersected exactly in double precision
/// (sim/primitive_intersect.h), so that a scene of primitives gives the hits
/// of the camera's analytic engine. Intersect() is thread-safe.

#include <cstdint>
#include <memory>
#include <optional>

#include <Eigen/Core>

#include "sim/scene_geometry.h"

namespace unveil {

struct SurfaceHit {
  double t{0.0};  ///< the hit is o + t·d
  Eigen::Vector3d normal_W{Eigen::Vector3d::Zero()};  ///< not normalised; either side
  Eigen::Vector3d color_rgb{Eigen::Vector3d::Zero()};
  bool ooi{false};
  int primitive{-1};  ///< the primitive hit, or −1
  int mesh{-1};       ///< the mesh hit, or −1
  std::uint32_t triangle{0};  ///< its triangle
};

class EmbreeScene {
 public:
  /// Builds the scene (its meshes must pass ValidateMesh()). Throws
  /// std::runtime_error with Embree's error when Embree fails.
  explicit EmbreeScene(const SceneGeometry& geometry);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  /// The first hit of the ray o + t·d with t in [0, t_max], or nothing.
  std::optional<SurfaceHit> Intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const;
  /// The same for `count` ≤ 16 rays from one origin, as one Embree packet
  /// (faster for neighbouring rays, as a camera's): hits[i] for d[i].
  void IntersectPacket(const Eigen::Vector3d& o, const Eigen::Vector3d* d, int count, double t_max,
                       std::optional<SurfaceHit>* hits) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace unveil
