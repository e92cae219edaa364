#include "lib/safety/projection_qp.h"

#include <limits>
#include <optional>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <gtest/gtest.h>

namespace unveil {
namespace {

// The brute-force solution: the projection of x0 onto each face (every set
// of at most n constraints with independent normals, held with equality),
// the feasible one nearest to x0. The optimum of the program is one of them.
std::optional<Eigen::VectorXd> BruteForce(const Eigen::VectorXd& x0, const std::vector<LinearConstraint>& cs) {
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

// Random programs in 6 dimensions (a twist) with up to 9 constraints, and
// in 3 with more constraints than dimensions: the same point as brute force.
TEST(ProjectionQp, MatchesBruteForce) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  int with_active = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Eigen::Index n = trial % 2 == 0 ? 6 : 3;
    const int m = 1 + trial % 9;
    Eigen::VectorXd x0(n);
    for (Eigen::Index i = 0; i < n; ++i) x0[i] = normal(rng);
    // Constraints through a common feasible point: never empty.
    Eigen::VectorXd inside(n);
    for (Eigen::Index i = 0; i < n; ++i) inside[i] = normal(rng);
    std::vector<LinearConstraint> cs;
    for (int k = 0; k < m; ++k) {
      LinearConstraint c;
      c.g = Eigen::VectorXd(n);
      for (Eigen::Index i = 0; i < n; ++i) c.g[i] = normal(rng);
      c.h = c.g.dot(inside) - std::abs(normal(rng));
      cs.push_back(c);
    }
    const ProjectionResult qp = ProjectOntoConstraints(x0, cs);
    const std::optional<Eigen::VectorXd> brute = BruteForce(x0, cs);
    ASSERT_TRUE(brute.has_value()) << trial;
    ASSERT_TRUE(qp.feasible) << trial;
    EXPECT_LT((qp.x - *brute).norm(), 1e-9) << trial << ": " << qp.x.transpose() << " vs " << brute->transpose();
    if (!qp.active.empty()) ++with_active;
  }
  EXPECT_GT(with_active, 200);  // most trials have constraints that bind
}

// Satisfied constraints leave x0 exactly as it was; one violated constraint
// moves x0 onto its plane along its normal.
TEST(ProjectionQp, UnchangedWhenSatisfiedAndOneFace) {
  Eigen::VectorXd x0(3);
  x0 << 1, 2, 3;
  LinearConstraint c{Eigen::Vector3d(0, 0, 1), 2.0};
  ProjectionResult r = ProjectOntoConstraints(x0, {c});
  EXPECT_TRUE(r.feasible);
  EXPECT_EQ(r.x, x0);
  EXPECT_TRUE(r.active.empty());
  c.h = 5.0;
  r = ProjectOntoConstraints(x0, {c});
  EXPECT_EQ(r.x, Eigen::Vector3d(1, 2, 5));
  EXPECT_EQ(r.active, std::vector<int>{0});
}

// x ≥ 1 and −x ≥ 0 cannot both hold: infeasible, x0 returned.
TEST(ProjectionQp, Infeasible) {
  Eigen::VectorXd x0(1);
  x0 << 0.5;
  const ProjectionResult r = ProjectOntoConstraints(x0, {{Eigen::VectorXd::Constant(1, 1.0), 1.0},
                                                        {Eigen::VectorXd::Constant(1, -1.0), 0.0}});
  EXPECT_FALSE(r.feasible);
  EXPECT_EQ(r.x, x0);
}

}  // namespace
}  // namespace unveil
