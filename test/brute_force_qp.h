#pragma once
// A brute-force solution of ProjectOntoConstraints()' program, for tests.

#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "lib/safety/projection_qp.h"

namespace unveil {

// The brute-force solution: the projection of x0 onto each face (every set
// of at most n constraints with independent normals, held with equality),
// the feasible one nearest to x0. The optimum of the program is one of them.
inline std::optional<Eigen::VectorXd> BruteForce(const Eigen::VectorXd& x0, const std::vector<LinearConstraint>& cs) {
  const int m = static_cast<int>(cs.size());
  const Eigen::Index n = x0.size();
  std::optional<Eigen::VectorXd> best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int mask = 0; mask < (1 << m); ++mask) {
    std::vector<int> set;
    for (int k = 0; k < m; ++k) {
      if (mask & (1 << k)) set.push_back(k);
    }
    if (static_cast<Eigen::Index>(set.size()) > n) continue;
    Eigen::VectorXd x = x0;
    if (!set.empty()) {
      Eigen::MatrixXd N(n, static_cast<Eigen::Index>(set.size()));
      Eigen::VectorXd h(static_cast<Eigen::Index>(set.size()));
      for (std::size_t j = 0; j < set.size(); ++j) {
        N.col(static_cast<Eigen::Index>(j)) = cs[static_cast<std::size_t>(set[j])].g;
        h[static_cast<Eigen::Index>(j)] = cs[static_cast<std::size_t>(set[j])].h;
      }
      const Eigen::MatrixXd M = N.transpose() * N;
      if (Eigen::FullPivLU<Eigen::MatrixXd>(M).rank() < M.rows()) continue;
      x = x0 + N * M.ldlt().solve(h - N.transpose() * x0);
    }
    bool feasible = true;
    for (const LinearConstraint& c : cs) feasible = feasible && c.g.dot(x) >= c.h - 1e-9;
    const double cost = (x - x0).squaredNorm();
    if (feasible && cost < best_cost) {
      best_cost = cost;
      best = x;
    }
  }
  return best;
}

}  // namespace unveil
