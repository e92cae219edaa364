#pragma once
/// @file
/// Poses across the ViSP boundary: an Eigen isometry X_AB is ViSP's aMb.

#include <Eigen/Geometry>
#include <visp3/core/vpHomogeneousMatrix.h>

namespace unveil {

inline vpHomogeneousMatrix ToVisp(const Eigen::Isometry3d& X) {
  vpHomogeneousMatrix M;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) M[r][c] = X.matrix()(r, c);
  }
  return M;
}

/// Re-orthonormalised (ViSP's iterative solutions leave rounding in it).
inline Eigen::Isometry3d FromVisp(const vpHomogeneousMatrix& M) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = M[r][c];
  }
  Eigen::Isometry3d X(m);
  X.linear() = Eigen::Quaterniond(X.rotation()).normalized().toRotationMatrix();
  return X;
}

}  // namespace unveil
