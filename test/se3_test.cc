#include "sim/se3.h"

#include <random>

#include <gtest/gtest.h>
#include <visp3/core/vpExponentialMap.h>

namespace unveil {
namespace {

// Our closed-form exp against ViSP's vpExponentialMap::direct, over random
// twists and durations, including the small-angle branch.
TEST(Se3, ExpMatchesVisp) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(-2.0, 2.0);
  for (int trial = 0; trial < 300; ++trial) {
    Twist V;
    for (int i = 0; i < 6; ++i) V[i] = uni(rng);
    if (trial % 3 == 0) V.tail<3>() *= 1e-5;  // θ below the Taylor switch
    const double dt = 0.5 + 0.25 * uni(rng);
    vpColVector v(6);
    for (int i = 0; i < 6; ++i) v[i] = V[i];
    const vpHomogeneousMatrix M = vpExponentialMap::direct(v, dt);
    const Eigen::Isometry3d X = ExpSE3(V, dt);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        EXPECT_NEAR(X.matrix()(r, c), M[r][c], 1e-12) << "trial " << trial;
      }
    }
  }
}

// A pure rotation about an axis through q (v = −ω × q) leaves q fixed, and
// integrating keeps R orthonormal over many steps.
TEST(Se3, RotationAboutAPointAndOrthonormality) {
  const Eigen::Vector3d q(0.3, -0.2, 2.0);
  const Eigen::Vector3d w(0.1, 0.7, -0.4);
  Twist V;
  V << -w.cross(q), w;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 10000; ++i) IntegrateBodyTwist(V, 0.002, &X);
  EXPECT_LT((X * q - q).norm(), 1e-9);
  EXPECT_LT((X.linear().transpose() * X.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(X.linear().determinant(), 1.0, 1e-14);
}

}  // namespace
}  // namespace unveil
