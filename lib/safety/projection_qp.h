#pragma once
/// @file
/// The safety filter's quadratic program: the point nearest to x0 that
/// satisfies a few linear inequalities,
///   min ½‖x − x0‖²  subject to  g_kᵀ x ≥ h_k,  k = 1..m,
/// solved exactly (in finitely many steps, to rounding) by Goldfarb and
/// Idnani's dual active-set method ("A numerically stable dual method for
/// solving strictly convex quadratic programs", Math. Programming 27, 1983)
/// with the identity as Hessian: it starts from x0 and adds the most
/// violated constraint, dropping those whose multiplier would turn
/// negative. No QP solver is packaged in Debian 12 (OSQP, qpOASES and
/// eiquadprog are not); a weighted norm is this one after scaling x.

#include <vector>

#include <Eigen/Core>

namespace unveil {

/// One inequality g·x ≥ h.
struct LinearConstraint {
  Eigen::VectorXd g;
  double h{0.0};
};

struct ProjectionResult {
  Eigen::VectorXd x;
  bool feasible{false};  ///< false: the constraints have no common point (x is then x0)
  std::vector<int> active;  ///< the constraints holding with equality at x
  int iterations{0};
};

/// Solves the program above; constraints with g = 0 are kept only as a
/// feasibility check (0 ≥ h). Tolerance: a constraint counts as satisfied
/// within 1e-12·(1 + |h|).
ProjectionResult ProjectOntoConstraints(const Eigen::VectorXd& x0, const std::vector<LinearConstraint>& constraints);

}  // namespace unveil
