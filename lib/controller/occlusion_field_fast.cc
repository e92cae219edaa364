#include "lib/controller/occlusion_field_fast.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lib/common/helper_thread.h"

namespace unveil {

OcclusionFieldWorkspace::OcclusionFieldWorkspace() = default;
OcclusionFieldWorkspace::~OcclusionFieldWorkspace() = default;
OcclusionFieldWorkspace::OcclusionFieldWorkspace(OcclusionFieldWorkspace&&) noexcept = default;
OcclusionFieldWorkspace& OcclusionFieldWorkspace::operator=(OcclusionFieldWorkspace&&) noexcept = default;

namespace {

constexpr double kNearRadii = 4.0;  // the near distance ρ, in capsule radii R
constexpr double kCellRadii = 2.0;  // the smallest cell side, in capsule radii R
constexpr Eigen::Index kShareFrom = Eigen::Index{1} << 16;  // obstacle points from which two threads share
constexpr double kInf = std::numeric_limits<double>::infinity();

// The cell of coordinate k (in cells from the grid's origin), clamped to
// [0, last]. k can be far outside (an OOI point 10^30 m away: fuzzing found
// k = 2·10^32), where casting it to an integer would be undefined.
std::int64_t ClampCell(double k, std::int64_t last) {
  if (!(k > 0.0)) return 0;
  return k >= static_cast<double>(last) ? last : static_cast<std::int64_t>(k);
}

// A dense grid of cubic cells over a box (the near box, or the finite
// obstacle points' bounding box) holding every point binned in it, x fastest. A point's cell is floor((q − origin)/side) on each axis: the
// same rounding, monotone in q, as the cell ranges a capsule visits.
struct Grid {
  Eigen::Vector3d origin{Eigen::Vector3d::Zero()};
  Eigen::Vector3d extent{Eigen::Vector3d::Zero()};
  double side{1.0}, inv_side{1.0};
  std::int64_t dims[3]{1, 1, 1};
  bool single{true};  // one cell holds every point (no point, or no representable extent)

  std::int64_t Cells() const { return dims[0] * dims[1] * dims[2]; }
  std::int64_t Index(std::int64_t x, std::int64_t y, std::int64_t z) const { return x + dims[0] * (y + dims[1] * z); }
  double Coordinate(double v, int a) const { return std::floor((v - origin[a]) * inv_side); }
  std::uint32_t CellOf(const double* q) const {
    if (single) return 0;
    std::int64_t c[3];
    // q ≥ origin: the truncation is the floor (and no call to floor()).
    for (int a = 0; a < 3; ++a) c[a] = ClampCell((q[a] - origin[a]) * inv_side, dims[a] - 1);
    return static_cast<std::uint32_t>(Index(c[0], c[1], c[2]));
  }
};

// Cells of side at least `radius` (the capsule's), and at most about one
// cell per point (at least 4096), so that the grid's memory and set-up
// follow m whatever the cloud's extent.
Grid MakeGrid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double radius, Eigen::Index points) {
  Grid g;
  g.origin = lo;
  g.extent = hi - lo;
  if (points == 0 || !g.extent.allFinite()) return g;
  const double cap = std::max(4096.0, static_cast<double>(points));
  double side = std::max({radius, g.extent.maxCoeff() * 1e-7, std::numeric_limits<double>::min()});
  for (int iteration = 0; iteration < 100; ++iteration) {
    double cells = 1.0;
    for (int a = 0; a < 3; ++a) cells *= std::floor(g.extent[a] / side) + 1.0;
    if (cells <= cap) break;
    side *= std::max(1.05, std::cbrt(cells / cap));
  }
  g.side = side;
  g.inv_side = 1.0 / side;
  double cells = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double d = std::floor(g.extent[a] * g.inv_side) + 1.0;
    cells *= d;
    g.dims[a] = static_cast<std::int64_t>(d);
  }
  g.single = !(cells <= 2.0 * cap);  // (not reached in practice: the loop above converges)
  if (g.single) g.dims[0] = g.dims[1] = g.dims[2] = 1;
  return g;
}

// Calls visit(begin, end) on ranges of the binned points that together hold
// every point within `radius` of the segment 0 → p (and others near it),
// each point at most once: for each slab of cells across p's dominant axis,
// the box of cells the capsule's piece in the slab can reach.
template <typename Visit>
void VisitCapsule(const Grid& g, const std::vector<std::uint32_t>& cell_start, const Eigen::Vector3d& p, double radius,
                  Visit&& visit) {
  if (g.single) {
    if (cell_start.back() > 0) visit(0u, cell_start.back());
    return;
  }
  // A margin for the rounding of the cell coordinates and of the bounds.
  const double scale = p.cwiseAbs().maxCoeff() + g.origin.cwiseAbs().maxCoeff() + g.extent.maxCoeff() + radius;
  const double r = radius + 1e-9 * scale;
  int a = 0;
  p.cwiseAbs().maxCoeff(&a);
  const int b = (a + 1) % 3, c = (a + 2) % 3;
  const double k_lo = g.Coordinate(std::min(0.0, p[a]) - r, a), k_hi = g.Coordinate(std::max(0.0, p[a]) + r, a);
  if (k_hi < 0.0 || k_lo > static_cast<double>(g.dims[a] - 1)) return;
  const std::int64_t k0 = ClampCell(k_lo, g.dims[a] - 1), k1 = ClampCell(k_hi, g.dims[a] - 1);
  std::int64_t lo[3], hi[3];
  for (std::int64_t k = k0; k <= k1; ++k) {
    // The part t ∈ [t0, t1] of the segment t·p within r of the slab.
    const double slab_lo = g.origin[a] + static_cast<double>(k) * g.side - r;
    const double slab_hi = g.origin[a] + static_cast<double>(k + 1) * g.side + r;
    double t0 = slab_lo / p[a], t1 = slab_hi / p[a];
    if (t0 > t1) std::swap(t0, t1);
    t0 = std::max(t0, 0.0);
    t1 = std::min(t1, 1.0);
    if (t0 > t1) continue;
    lo[a] = hi[a] = k;
    bool empty = false;
    for (const int x : {b, c}) {
      const double s0 = t0 * p[x], s1 = t1 * p[x];
      const double x_lo = g.Coordinate(std::min(s0, s1) - r, x), x_hi = g.Coordinate(std::max(s0, s1) + r, x);
      if (x_hi < 0.0 || x_lo > static_cast<double>(g.dims[x] - 1)) {
        empty = true;
        break;
      }
      lo[x] = ClampCell(x_lo, g.dims[x] - 1);
      hi[x] = ClampCell(x_hi, g.dims[x] - 1);
    }
    if (empty) continue;
    for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y) {  // a row of cells: one contiguous range
        const std::uint32_t begin = cell_start[static_cast<std::size_t>(g.Index(lo[0], y, z))];
        const std::uint32_t end = cell_start[static_cast<std::size_t>(g.Index(hi[0], y, z) + 1)];
        if (begin < end) visit(begin, end);
      }
    }
  }
}

// Whether every point of the grid's box is within `radius` of the segment
// 0 → p (the distance to a segment is convex: its largest is at a corner).
bool CapsuleHoldsGrid(const Grid& g, const Eigen::Vector3d& p, double radius) {
  if (g.single) return true;
  const double p_sq = p.squaredNorm();
  for (int corner = 0; corner < 8; ++corner) {
    Eigen::Vector3d q = g.origin;
    for (int a = 0; a < 3; ++a) q[a] += (corner >> a & 1) ? static_cast<double>(g.dims[a]) * g.side : 0.0;
    const double t = std::max(0.0, std::min(1.0, q.dot(p) / p_sq));
    if (!((q - t * p).norm() <= radius)) return false;
  }
  return true;
}

// The along-ray test and r̂ of a pair with ComputeRayObstaclePair()'s
// arithmetic: r̂, or +∞ for a pair in another case of eq. (nearest).
struct RayGeometry {
  explicit RayGeometry(const Eigen::Vector3d& p_i) : length(p_i.norm()), dir(p_i / length) {}
  double RHat(const OcclusionFieldParams& params, const Eigen::Map<const Eigen::Vector3d>& p_o) const {
    const double projection = dir.dot(p_o);
    if (!(projection > 0.0 && projection < length)) return kInf;
    const Eigen::Vector3d p_hat = projection * dir;
    return (p_hat - p_o).norm() - params.d_c;
  }
  double length;
  Eigen::Vector3d dir;
};

}  // namespace

namespace {

// One evaluation of the fast field: its inputs, its grid of obstacle points,
// its rays and its one or two threads.
class FastField {
 public:
  FastField(const OcclusionFieldParams& params, const Points3& p_ooi_C, const Points3& p_obstacle_C,
            OcclusionFieldWorkspace* ws, OcclusionFieldResult* result)
      : params_(params), p_ooi_C_(p_ooi_C), p_obstacle_C_(p_obstacle_C), ws_(ws), result_(result),
        radius_(params.d_c + params.d_0),  // a pair acts only within R of the segment
        m_all_(p_obstacle_C.cols()),
        parts_(params.threads > 1 && m_all_ >= kShareFrom ? 2 : 1),
        near_(std::max(radius_, kNearRadii * radius_)) {
    CollectRays();
    // The non-finite points are skipped and counted, as by the reference
    // (one vectorised test of the whole cloud in the common case).
    all_finite_ = p_obstacle_C.allFinite();
    if (!all_finite_) {
      for (Eigen::Index j = 0; j < m_all_; ++j) result->skipped_obstacle += p_obstacle_C.col(j).allFinite() ? 0 : 1;
    }
    result->m = static_cast<int>(m_all_ - result->skipped_obstacle);
  }

  bool no_rays() const { return ws_->rays_.empty(); }

  // 1. The near points (all: every finite point) binned in the grid by a
  // counting sort, each part's points in their own slots after the earlier
  // part's. (Each ray sorts its acting pairs by column: the order within a
  // cell does not matter.) A point outside the near box costs one test (a
  // non-finite one fails it: comparisons with NaN are false).
  void Bin(bool all);
  // 2. Each ray's candidates: the points in the cells its capsule of radius
  // R reaches. Every along-ray pair among them gives its r̂ to the minimum;
  // those with r̂ < d_0 are evaluated by the reference's pair function and
  // summed in ascending column, as the reference sums them.
  void SumActingPairs();
  // 3. No candidate within d_0: the smallest r̂, which may belong to a point
  // outside every capsule (SmallestNearRHat(), then SmallestRHatOfAll()).
  double SmallestRHat();

 private:
  // The rays (the usable OOI points), and the near box: the box of their
  // segments, padded by the near distance ρ. Only points within ρ are
  // binned at first: every point that can act (ρ ≥ R), and usually the one
  // that gives min r̂. Points beyond it cost one test each.
  void CollectRays();
  // Each ray visits the capsule of radius min(ρ, best + d_c) (no point
  // beyond best + d_c can beat best), each part keeping its own best; exact
  // if best + d_c ≤ ρ, since every point not binned is farther than ρ from
  // every segment.
  double SmallestNearRHat();
  // Every finite point binned, each ray's capsule grown from 2R until it
  // holds `best` or the whole grid.
  double SmallestRHatOfAll(double best);

  // body(part) for each part, on both threads if there are two.
  template <typename Body>
  void Run(const Body& body) {
    if (parts_ == 1) return body(0);
    if (!ws_->helper_) ws_->helper_ = std::make_unique<HelperThread>();
    ws_->helper_->RunPair(body);
  }
  Eigen::Index PartBegin(int part) const { return m_all_ * part / parts_; }
  // body(ray) for the rays of `part`.
  template <typename Body>
  void ForRays(int part, const Body& body) {
    const int ray_parts = ws_->rays_.size() >= 2 ? parts_ : 1;
    if (part >= ray_parts) return;
    for (std::size_t k = static_cast<std::size_t>(part); k < ws_->rays_.size(); k += static_cast<std::size_t>(ray_parts)) {
      body(ws_->rays_[k]);
    }
  }
  Eigen::Map<const Eigen::Vector3d> Point(std::uint32_t s) const {
    return Eigen::Map<const Eigen::Vector3d>(&ws_->xyz_[3 * std::size_t{s}]);
  }

  const OcclusionFieldParams& params_;
  const Points3& p_ooi_C_;
  const Points3& p_obstacle_C_;
  OcclusionFieldWorkspace* ws_;
  OcclusionFieldResult* result_;
  const double radius_;
  const Eigen::Index m_all_;
  const int parts_;
  const double near_;  // ρ
  bool all_finite_{true};
  Eigen::Vector3d near_lo_{Eigen::Vector3d::Zero()}, near_hi_{Eigen::Vector3d::Zero()};
  Grid grid_;
};

void FastField::CollectRays() {
  ws_->rays_.clear();
  Eigen::Vector3d rays_lo = Eigen::Vector3d::Zero(), rays_hi = Eigen::Vector3d::Zero();  // (the camera centre)
  for (Eigen::Index i = 0; i < p_ooi_C_.cols(); ++i) {
    const Eigen::Vector3d p_i = p_ooi_C_.col(i);
    if (!UsablePivot(p_i)) continue;
    ws_->rays_.push_back({i, Eigen::Vector3d::Zero(), 0, 0, kInf});
    rays_lo = rays_lo.cwiseMin(p_i);
    rays_hi = rays_hi.cwiseMax(p_i);
  }
  const double pad = near_ * (1.0 + 1e-9) + 1e-9 * (rays_hi - rays_lo).cwiseAbs().maxCoeff() + 1e-12;
  near_lo_ = rays_lo - Eigen::Vector3d::Constant(pad);
  near_hi_ = rays_hi + Eigen::Vector3d::Constant(pad);
  grid_ = no_rays() ? Grid() : MakeGrid(near_lo_, near_hi_, kCellRadii * radius_, m_all_);
}

void FastField::Bin(bool all) {
  const std::size_t cells = static_cast<std::size_t>(grid_.Cells());
  const bool none = no_rays();
  Run([&](int part) {
    std::vector<std::uint32_t>& count_of = ws_->offsets_[part];
    count_of.assign(cells, 0);
    std::uint32_t* const count = count_of.data();
    std::vector<std::pair<std::uint32_t, std::uint32_t>>& binned = ws_->binned_[part];  // (column, cell)
    binned.clear();
    const double* const xyz = p_obstacle_C_.data();
    const Grid g = grid_;  // (locals: the stores below cannot alias them)
    const Eigen::Index begin = PartBegin(part), end = PartBegin(part + 1);
    auto add = [&](Eigen::Index j) {
      const std::uint32_t cell = g.CellOf(xyz + 3 * j);
      ++count[cell];
      binned.emplace_back(static_cast<std::uint32_t>(j), cell);
    };
    if (all) {
      for (Eigen::Index j = begin; j < end; ++j) {
        if (all_finite_ || p_obstacle_C_.col(j).allFinite()) add(j);
      }
      return;
    }
    if (none) return;
    const double lo0 = near_lo_[0], lo1 = near_lo_[1], lo2 = near_lo_[2];
    const double hi0 = near_hi_[0], hi1 = near_hi_[1], hi2 = near_hi_[2];
    for (Eigen::Index j = begin; j < end; ++j) {
      const double* q = xyz + 3 * j;
      if (q[2] >= lo2 && q[2] <= hi2 && q[0] >= lo0 && q[0] <= hi0 && q[1] >= lo1 && q[1] <= hi1) add(j);
    }
  });
  ws_->cell_start_.resize(cells + 1);
  std::uint32_t next = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    ws_->cell_start_[c] = next;
    for (int part = 0; part < parts_; ++part) {
      const std::uint32_t count = ws_->offsets_[part][c];
      ws_->offsets_[part][c] = next;
      next += count;
    }
  }
  ws_->cell_start_[cells] = next;
  ws_->points_.resize(next);
  ws_->xyz_.resize(3 * static_cast<std::size_t>(next));
  Run([&](int part) {
    std::vector<std::uint32_t>& slot = ws_->offsets_[part];
    for (const auto& [j, cell] : ws_->binned_[part]) {
      const std::uint32_t s = slot[cell]++;
      ws_->points_[s] = j;
      const double* q = p_obstacle_C_.col(j).data();
      double* to = &ws_->xyz_[3 * static_cast<std::size_t>(s)];
      to[0] = q[0];
      to[1] = q[1];
      to[2] = q[2];
    }
  });
}

void FastField::SumActingPairs() {
  Run([&](int part) {
    std::vector<OcclusionFieldWorkspace::Acting>& acting = ws_->acting_[part];
    ForRays(part, [&](OcclusionFieldWorkspace::Ray& ray) {
      const Eigen::Vector3d p_i = p_ooi_C_.col(ray.column);
      const RayGeometry geometry(p_i);
      acting.clear();
      VisitCapsule(grid_, ws_->cell_start_, p_i, radius_, [&](std::uint32_t begin, std::uint32_t end) {
        for (std::uint32_t s = begin; s < end; ++s) {
          const double r_hat = geometry.RHat(params_, Point(s));
          if (r_hat < ray.min_r_hat) ray.min_r_hat = r_hat;
          if (!(r_hat < params_.d_0)) continue;
          const RayObstaclePair pair = ComputeRayObstaclePair(params_, p_i, Point(s));
          if (pair.omega.isZero(0.0)) continue;
          acting.push_back({ws_->points_[s], pair.inside, pair.omega});
        }
      });
      std::sort(acting.begin(), acting.end(), [](const auto& x, const auto& y) { return x.column < y.column; });
      for (const auto& pair : acting) {
        ray.omega_i += pair.omega;
        ++ray.active_pairs;
        if (pair.inside) ++ray.inside_pairs;
      }
    });
  });
  for (const auto& ray : ws_->rays_) result_->min_r_hat = std::min(result_->min_r_hat, ray.min_r_hat);
}

double FastField::SmallestRHat() {
  const double best = SmallestNearRHat();
  return best + params_.d_c <= near_ ? best : SmallestRHatOfAll(best);
}

double FastField::SmallestNearRHat() {
  double best_of[2] = {result_->min_r_hat, result_->min_r_hat};
  Run([&](int part) {
    double& best = best_of[part];
    ForRays(part, [&](const OcclusionFieldWorkspace::Ray& ray) {
      const Eigen::Vector3d p_i = p_ooi_C_.col(ray.column);
      const RayGeometry geometry(p_i);
      const double reach = std::isfinite(best) ? std::min(near_, best + params_.d_c) : near_;
      VisitCapsule(grid_, ws_->cell_start_, p_i, reach, [&](std::uint32_t begin, std::uint32_t end) {
        for (std::uint32_t s = begin; s < end; ++s) best = std::min(best, geometry.RHat(params_, Point(s)));
      });
    });
  });
  return std::min(best_of[0], best_of[1]);
}

double FastField::SmallestRHatOfAll(double best) {
  // Every finite point, in a grid over their box.
  Eigen::Vector3d lo_of[2], hi_of[2];
  Run([&](int part) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = Eigen::Vector3d::Constant(-kInf);
    for (Eigen::Index j = PartBegin(part), end = PartBegin(part + 1); j < end; ++j) {
      if (!all_finite_ && !p_obstacle_C_.col(j).allFinite()) continue;
      lo = lo.cwiseMin(p_obstacle_C_.col(j));
      hi = hi.cwiseMax(p_obstacle_C_.col(j));
    }
    lo_of[part] = lo;
    hi_of[part] = hi;
  });
  const Eigen::Vector3d lo = parts_ == 2 ? lo_of[0].cwiseMin(lo_of[1]) : lo_of[0];
  const Eigen::Vector3d hi = parts_ == 2 ? hi_of[0].cwiseMax(hi_of[1]) : hi_of[0];
  grid_ = MakeGrid(lo, hi, kCellRadii * radius_, result_->m);
  Bin(true);
  double best_of[2] = {best, best};
  Run([&](int part) {
    double& part_best = best_of[part];
    ForRays(part, [&](const OcclusionFieldWorkspace::Ray& ray) {
      const Eigen::Vector3d p_i = p_ooi_C_.col(ray.column);
      const RayGeometry geometry(p_i);
      double reach = std::isfinite(part_best) ? part_best + params_.d_c : std::max(2.0 * radius_, grid_.side);
      for (;;) {
        VisitCapsule(grid_, ws_->cell_start_, p_i, reach, [&](std::uint32_t begin, std::uint32_t end) {
          for (std::uint32_t s = begin; s < end; ++s) part_best = std::min(part_best, geometry.RHat(params_, Point(s)));
        });
        if (part_best + params_.d_c <= reach || CapsuleHoldsGrid(grid_, p_i, reach)) break;
        reach = std::isfinite(part_best) ? part_best + params_.d_c : 2.0 * reach;
      }
    });
  });
  return std::min(best_of[0], best_of[1]);
}

}  // namespace

OcclusionFieldResult ComputeOcclusionFieldFast(const OcclusionFieldParams& params, const Points3& p_ooi_C,
                                               const Points3& p_obstacle_C, OcclusionFieldWorkspace* ws) {
  OcclusionFieldResult result;
  result.min_r_hat = kInf;
  FastField field(params, p_ooi_C, p_obstacle_C, ws, &result);
  field.Bin(false);
  if (field.no_rays()) {
    SumOverPivots(params, p_ooi_C, &result, [](Eigen::Index, const Eigen::Vector3d&) -> Eigen::Vector3d {
      return Eigen::Vector3d::Zero();  // (not called: no usable pivot)
    });
    return result;
  }
  field.SumActingPairs();
  if (!(result.min_r_hat < params.d_0) && result.m > 0) result.min_r_hat = field.SmallestRHat();
  std::size_t next_ray = 0;
  SumOverPivots(params, p_ooi_C, &result, [&](Eigen::Index, const Eigen::Vector3d&) {
    const auto& ray = ws->rays_[next_ray++];
    result.active_pairs += ray.active_pairs;
    result.inside_pairs += ray.inside_pairs;
    return ray.omega_i;
  });
  return result;
}

}  // namespace unveil
