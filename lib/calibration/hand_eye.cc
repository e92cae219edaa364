#include "lib/calibration/hand_eye.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fcntl.h>
#include <unistd.h>

#include <Eigen/Dense>

#include <visp3/vision/vpHandEyeCalibration.h>

#include "lib/common/check.h"
#include "lib/robot/visp_pose.h"

namespace unveil {
namespace {

// Exp of a twist ξ = [ρ; φ] (a small motion, first order in ρ).
Eigen::Isometry3d Exp(const Eigen::Matrix<double, 6, 1>& xi) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d phi = xi.tail<3>();
  if (phi.norm() > 0.0) X.linear() = Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix();
  X.translation() = xi.head<3>();
  return X;
}

// The pairs' residuals for mount X_EC and target X_BT: per pair, the
// translation of E = X_BTᵀ X_BE X_EC X_CT and its rotation vector times
// `lever` (a rotation counts as the displacement it makes at that distance).
Eigen::VectorXd Residuals(const std::vector<HandEyePair>& pairs, const Eigen::Isometry3d& X_EC,
                          const Eigen::Isometry3d& X_BT, double lever) {
  Eigen::VectorXd r(6 * static_cast<Eigen::Index>(pairs.size()));
  const Eigen::Isometry3d X_TB = X_BT.inverse();
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Eigen::Isometry3d E = X_TB * pairs[i].X_BE * X_EC * pairs[i].X_CT;
    const Eigen::AngleAxisd a(E.rotation());
    r.segment<3>(6 * static_cast<Eigen::Index>(i)) = E.translation();
    r.segment<3>(6 * static_cast<Eigen::Index>(i) + 3) = lever * a.angle() * a.axis();
  }
  return r;
}

// Gauss-Newton on (X_EC, X_BT) from ViSP's solution: the least squares of
// every pair's disagreement on where the target is, which weighs each
// pose's measurement as it was taken (ViSP's solution solves the motions
// between poses, AX = XB, and gives more weight to the poses that take
// part in more of them).
void Refine(const std::vector<HandEyePair>& pairs, Eigen::Isometry3d* X_EC, Eigen::Isometry3d* X_BT) {
  double lever = 0.0;
  for (const HandEyePair& p : pairs) lever += p.X_CT.translation().norm();
  lever = std::max(lever / static_cast<double>(pairs.size()), 0.01);
  const double h = 1e-7;
  for (int iteration = 0; iteration < 30; ++iteration) {
    const Eigen::VectorXd r = Residuals(pairs, *X_EC, *X_BT, lever);
    Eigen::MatrixXd J(r.size(), 12);
    for (int k = 0; k < 12; ++k) {
      Eigen::Matrix<double, 6, 1> xi = Eigen::Matrix<double, 6, 1>::Zero();
      xi[k % 6] = h;
      const Eigen::VectorXd r_k = k < 6 ? Residuals(pairs, *X_EC * Exp(xi), *X_BT, lever)
                                        : Residuals(pairs, *X_EC, *X_BT * Exp(xi), lever);
      J.col(k) = (r_k - r) / h;
    }
    Eigen::Matrix<double, 12, 1> step = J.colPivHouseholderQr().solve(-r);
    if (!step.allFinite()) return;
    // The step, halved until it lowers the cost (at most 10 times).
    bool lowered = false;
    for (int halving = 0; halving < 10 && !lowered; ++halving, step *= 0.5) {
      const Eigen::Isometry3d X_EC_next = *X_EC * Exp(step.head<6>()), X_BT_next = *X_BT * Exp(step.tail<6>());
      if (Residuals(pairs, X_EC_next, X_BT_next, lever).squaredNorm() < r.squaredNorm()) {
        *X_EC = X_EC_next;
        *X_BT = X_BT_next;
        lowered = true;
      }
    }
    // Done when no step lowers it, or the step is below a nanometre (its
    // rotations scaled to metres by the lever, as in the residuals).
    Eigen::Matrix<double, 12, 1> scaled = step * 2.0;  // the last step tried
    scaled.segment<3>(3) *= lever;
    scaled.segment<3>(9) *= lever;
    if (!lowered || scaled.norm() < 1e-9) return;
  }
}

// ViSP 3.5's calibrate prints its steps with printf: the caller reports
// its own residuals, so standard output is sent to /dev/null for the call
// (the process's descriptor 1: not for a program that prints from other
// threads meanwhile).
class QuietStdout {
 public:
  QuietStdout() {
    std::fflush(stdout);
    saved_ = dup(STDOUT_FILENO);
    const int null = open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) dup2(null, STDOUT_FILENO);
    if (null >= 0) close(null);
  }
  ~QuietStdout() {
    std::fflush(stdout);
    if (saved_ >= 0) {
      dup2(saved_, STDOUT_FILENO);
      close(saved_);
    }
  }
  QuietStdout(const QuietStdout&) = delete;
  QuietStdout& operator=(const QuietStdout&) = delete;

 private:
  int saved_{-1};
};

// The smallest angle (rad) that turns one axis into the other, either way round.
double AxisAngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(std::abs(a.dot(b)), 0.0, 1.0));
}

}  // namespace

HandEyeResiduals MountResiduals(const std::vector<HandEyePair>& pairs, const Eigen::Isometry3d& X_EC) {
  UNVEIL_THROW_UNLESS(!pairs.empty(), "hand-eye: no pairs to judge a mount by");
  std::vector<Eigen::Isometry3d> X_BT;
  X_BT.reserve(pairs.size());
  for (const HandEyePair& p : pairs) X_BT.push_back(p.X_BE * X_EC * p.X_CT);
  // The mean: translations averaged; rotations as unit quaternions on the
  // first one's hemisphere, averaged and normalised (the chordal mean, to
  // second order in the spread).
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector4d q_sum = Eigen::Vector4d::Zero();
  const Eigen::Quaterniond q0(X_BT.front().rotation());
  for (const Eigen::Isometry3d& X : X_BT) {
    t += X.translation();
    Eigen::Quaterniond q(X.rotation());
    if (q.dot(q0) < 0.0) q.coeffs() = -q.coeffs();
    q_sum += q.coeffs();
  }
  HandEyeResiduals r;
  r.X_BT.translation() = t / static_cast<double>(X_BT.size());
  Eigen::Quaterniond q_mean;
  q_mean.coeffs() = q_sum.normalized();
  r.X_BT.linear() = q_mean.toRotationMatrix();
  double t2 = 0.0, a2 = 0.0;
  for (const Eigen::Isometry3d& X : X_BT) {
    const double dt = (X.translation() - r.X_BT.translation()).norm();
    const double da = Eigen::AngleAxisd(r.X_BT.rotation().transpose() * X.rotation()).angle();
    r.translation.push_back(dt);
    r.rotation.push_back(da);
    t2 += dt * dt;
    a2 += da * da;
    r.translation_max = std::max(r.translation_max, dt);
    r.rotation_max = std::max(r.rotation_max, da);
  }
  r.translation_rms = std::sqrt(t2 / static_cast<double>(X_BT.size()));
  r.rotation_rms = std::sqrt(a2 / static_cast<double>(X_BT.size()));
  return r;
}

HandEyeResult CalibrateHandEye(const std::vector<HandEyePair>& pairs) {
  UNVEIL_THROW_UNLESS(pairs.size() >= 3, "hand-eye: need at least 3 pairs (flange pose, target pose), got "
                                             << pairs.size());
  std::vector<vpHomogeneousMatrix> cMo, rMe;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    UNVEIL_THROW_UNLESS(pairs[i].X_BE.matrix().allFinite() && pairs[i].X_CT.matrix().allFinite(),
                        "hand-eye: pair " << i + 1 << " holds a non-finite pose");
    cMo.push_back(ToVisp(pairs[i].X_CT));
    rMe.push_back(ToVisp(pairs[i].X_BE));
  }
  // AX = XB determines X only if the flange's motions turn about two axes
  // at least: look for two motions (from one pose to another, each turning
  // by more than a degree) whose axes are 5° or more apart.
  const double min_turn = 1.0 * M_PI / 180.0, min_axes_angle = 5.0 * M_PI / 180.0;
  std::vector<Eigen::Vector3d> axes;
  double widest = 0.0;
  for (std::size_t i = 0; i < pairs.size() && widest < min_axes_angle; ++i) {
    for (std::size_t j = i + 1; j < pairs.size() && widest < min_axes_angle; ++j) {
      const Eigen::AngleAxisd motion(pairs[i].X_BE.rotation().transpose() * pairs[j].X_BE.rotation());
      if (!(motion.angle() > min_turn)) continue;
      for (const Eigen::Vector3d& axis : axes) widest = std::max(widest, AxisAngleBetween(axis, motion.axis()));
      axes.push_back(motion.axis());
    }
  }
  UNVEIL_THROW_UNLESS(widest >= min_axes_angle,
                      "hand-eye: the flange's motions between the "
                          << pairs.size() << " poses turn about one axis (the widest angle between their axes is "
                          << widest * 180.0 / M_PI
                          << "°, at least 5° needed): tilt the flange about two different axes");
  vpHomogeneousMatrix eMc;
  // ViSP: 0 solved, 1 its refinement did not converge in its iterations
  // (the estimate stands: the refinement below takes it from there), −1
  // a rank failure.
  int status = -1;
  try {
    const QuietStdout quiet;
    status = vpHandEyeCalibration::calibrate(cMo, rMe, eMc);
  } catch (const std::exception& e) {
    UNVEIL_THROW_UNLESS(false, "hand-eye: ViSP's vpHandEyeCalibration failed on " << pairs.size()
                                                                                   << " pairs: " << e.what());
  }
  UNVEIL_THROW_UNLESS(status == 0 || status == 1, "hand-eye: ViSP's vpHandEyeCalibration failed (status "
                                                      << status << ") on " << pairs.size() << " pairs");
  HandEyeResult result;
  result.X_EC = FromVisp(eMc);
  UNVEIL_THROW_UNLESS(result.X_EC.matrix().allFinite(), "hand-eye: the solved mount is not finite");
  Eigen::Isometry3d X_BT = MountResiduals(pairs, result.X_EC).X_BT;
  Refine(pairs, &result.X_EC, &X_BT);
  result.residuals = MountResiduals(pairs, result.X_EC);
  return result;
}

}  // namespace unveil
