#include "sim/se3.h"

#include <cmath>

#include <Eigen/SVD>

namespace unveil {
namespace {

Eigen::Matrix3d Hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return S;
}

}  // namespace

Eigen::Isometry3d ExpSE3(const Twist& V, double dt) {
  const Eigen::Vector3d v = V.head<3>() * dt;
  const Eigen::Vector3d w = V.tail<3>() * dt;
  const double theta = w.norm();
  const Eigen::Matrix3d W = Hat(w);
  const Eigen::Matrix3d W2 = W * W;
  double a, b, c;  // sinθ/θ, (1−cosθ)/θ², (θ−sinθ)/θ³
  if (theta < 1e-4) {  // Taylor series, accurate to ~1e-17 there
    const double t2 = theta * theta;
    a = 1.0 - t2 / 6.0;
    b = 0.5 - t2 / 24.0;
    c = 1.0 / 6.0 - t2 / 120.0;
  } else {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / (theta * theta);
    c = (theta - std::sin(theta)) / (theta * theta * theta);
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Matrix3d::Identity() + a * W + b * W2;  // Rodrigues
  X.translation() = (Eigen::Matrix3d::Identity() + b * W + c * W2) * v;
  return X;
}

void IntegrateBodyTwist(const Twist& V_C, double dt, Eigen::Isometry3d* X_WC) {
  *X_WC = *X_WC * ExpSE3(V_C, dt);
  // Project back onto SO(3): R = U Vᵀ of its SVD.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(X_WC->linear(),
                                        Eigen::ComputeFullU | Eigen::ComputeFullV);
  X_WC->linear() = svd.matrixU() * svd.matrixV().transpose();
}

}  // namespace unveil
