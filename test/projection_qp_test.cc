#include "lib/safety/projection_qp.h"

#include <random>

#include <gtest/gtest.h>

#include "test/brute_force_qp.h"

namespace unveil {
namespace {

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
