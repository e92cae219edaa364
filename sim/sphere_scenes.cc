#include "sim/sphere_scenes.h"

#include "lib/common/check.h"

namespace unveil {
namespace {

std::uint64_t SplitMix64(std::uint64_t* x) {
  std::uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

SceneRandom::SceneRandom(std::uint64_t seed) {
  for (auto& s : s_) s = SplitMix64(&seed);
}

double SceneRandom::Uniform(double lo, double hi) {
  // xoshiro256** step.
  const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  const double unit = static_cast<double>(result >> 11) * 0x1.0p-53;  // [0, 1)
  return lo + (hi - lo) * unit;
}

SphereScene GenerateSphereScene(std::uint64_t seed, int num_ooi_points, int num_obstacles) {
  UNVEIL_THROW_UNLESS(num_ooi_points >= 2,
                      "the OOI needs at least 2 points, got " << num_ooi_points);
  UNVEIL_THROW_UNLESS(num_obstacles >= 0,
                      "the number of obstacles must be >= 0, got " << num_obstacles);
  SphereScene scene;
  scene.seed = seed;
  SceneRandom random(seed);
  const Eigen::Vector3d offset(1.8, -0.7, 0.1);
  for (int j = 0; j < num_obstacles; ++j) {
    Eigen::Vector3d u;
    for (int a = 0; a < 3; ++a) u[a] = random.Uniform(-0.5, 0.5);
    scene.obstacle_centers_W.push_back(u + offset);
  }
  const Eigen::Vector3d p_0(3.0, -0.1, 0.6);
  const Eigen::Vector3d p_1(3.0, 0.1, 1.4);
  for (int i = 0; i < num_ooi_points; ++i) {
    const double sigma = static_cast<double>(i) / (num_ooi_points - 1);
    scene.ooi_samples_W.push_back(p_0 + sigma * (p_1 - p_0));
  }
  scene.roi_center_W = 0.5 * (p_0 + p_1);
  Eigen::Matrix3d R_WC;
  R_WC << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  scene.X_WC0.linear() = R_WC;
  scene.X_WC0.translation().setZero();
  return scene;
}

}  // namespace unveil
