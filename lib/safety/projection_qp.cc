#include "lib/safety/projection_qp.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace unveil {
namespace {

double Slack(const LinearConstraint& c, const Eigen::VectorXd& x) { return c.g.dot(x) - c.h; }
double Tolerance(const LinearConstraint& c) { return 1e-12 * (1.0 + std::abs(c.h)); }

}  // namespace

ProjectionResult ProjectOntoConstraints(const Eigen::VectorXd& x0, const std::vector<LinearConstraint>& constraints) {
  ProjectionResult result;
  result.x = x0;
  const int m = static_cast<int>(constraints.size());
  const Eigen::Index n = x0.size();
  // Zero rows: 0 ≥ h or nothing can satisfy them.
  for (const LinearConstraint& c : constraints) {
    if (c.g.squaredNorm() == 0.0 && c.h > Tolerance(c)) return result;
  }
  Eigen::VectorXd x = x0;
  std::vector<int> active;     // indices into constraints
  std::vector<double> lambda;  // their multipliers, ≥ 0
  const int max_iterations = 20 * (m + 1) + 100;
  int iterations = 0;
  while (true) {
    // The most violated constraint not yet active.
    int p = -1;
    double worst = 0.0;
    for (int k = 0; k < m; ++k) {
      if (std::find(active.begin(), active.end(), k) != active.end()) continue;
      const LinearConstraint& c = constraints[static_cast<std::size_t>(k)];
      if (c.g.squaredNorm() == 0.0) continue;
      const double s = Slack(c, x);
      if (s < -Tolerance(c) && s < worst) {
        worst = s;
        p = k;
      }
    }
    if (p < 0) break;  // every constraint holds: x is the projection
    const Eigen::VectorXd& np = constraints[static_cast<std::size_t>(p)].g;
    double lambda_p = 0.0;
    while (true) {
      if (++iterations > max_iterations) return result;  // (not reached for a consistent set: the method is finite)
      const Eigen::Index q = static_cast<Eigen::Index>(active.size());
      Eigen::VectorXd z = np, r(q);
      if (q > 0) {
        Eigen::MatrixXd N(n, q);
        for (Eigen::Index j = 0; j < q; ++j) N.col(j) = constraints[static_cast<std::size_t>(active[static_cast<std::size_t>(j)])].g;
        r = (N.transpose() * N).ldlt().solve(N.transpose() * np);
        z = np - N * r;
      }
      // The largest dual step before an active multiplier reaches zero.
      double t1 = std::numeric_limits<double>::infinity();
      int drop = -1;
      for (Eigen::Index j = 0; j < q; ++j) {
        if (r[j] > 1e-14) {
          const double t = lambda[static_cast<std::size_t>(j)] / r[j];
          if (t < t1) {
            t1 = t;
            drop = static_cast<int>(j);
          }
        }
      }
      const double zz = z.squaredNorm();
      const bool dependent = zz <= 1e-24 * std::max(1.0, np.squaredNorm());
      double t2 = std::numeric_limits<double>::infinity();
      if (!dependent) t2 = -Slack(constraints[static_cast<std::size_t>(p)], x) / zz;
      if (dependent && drop < 0) return result;  // the constraints exclude each other
      const double t = std::min(t1, t2);
      if (!dependent) x += t * z;
      for (Eigen::Index j = 0; j < q; ++j) lambda[static_cast<std::size_t>(j)] -= t * r[j];
      lambda_p += t;
      if (t2 <= t1) {  // a full step: p holds with equality
        active.push_back(p);
        lambda.push_back(lambda_p);
        break;
      }
      // A partial step: the constraint whose multiplier reached zero leaves.
      active.erase(active.begin() + drop);
      lambda.erase(lambda.begin() + drop);
    }
  }
  result.x = x;
  result.feasible = true;
  result.active = active;
  result.iterations = iterations;
  return result;
}

}  // namespace unveil
