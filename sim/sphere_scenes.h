#pragma once
/// @file
/// The sphere scenes of the paper's simulation study ("Performance analysis
/// through simulations"), generated at random: five obstacle spheres,
/// centres p_o,j = U3(−0.5, 0.5) + [1.8 −0.7 0.1], the camera at the origin with R_WC = [0 0 1; 1 0 0; 0 1 0], and the OOI the
/// segment p_L(σ) = p_0 + σ(p_1 − p_0), p_0 = [3 −0.1 0.6], p_1 = [3 0.1 1.4],
/// sampled at N points; ROI centre at its middle.

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

namespace unveil {

struct SphereScene {
  std::uint64_t seed{0};
  std::vector<Eigen::Vector3d> obstacle_centers_W;  ///< p_o,j
  std::vector<Eigen::Vector3d> ooi_samples_W;       ///< p_L(σ_i)
  Eigen::Vector3d roi_center_W{Eigen::Vector3d::Zero()};
  Eigen::Isometry3d X_WC0{Eigen::Isometry3d::Identity()};  ///< initial camera pose
};

/// A reproducible uniform generator: splitmix64-seeded xoshiro256**, so a
/// scene depends only on its seed, on any standard library.
class SceneRandom {
 public:
  explicit SceneRandom(std::uint64_t seed);
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi);

 private:
  std::uint64_t s_[4];
};

/// The paper's obstacles per scene.
inline constexpr int kSphereSceneObstacles = 5;

/// Generates scene `seed` with `num_ooi_points` ≥ 2 samples at σ = i/(N−1).
SphereScene GenerateSphereScene(std::uint64_t seed, int num_ooi_points,
                              int num_obstacles = kSphereSceneObstacles);

}  // namespace unveil
