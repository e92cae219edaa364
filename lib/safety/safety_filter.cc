#include "lib/safety/safety_filter.h"

#include <algorithm>
#include <cmath>

#include "lib/common/check.h"
#include "lib/loop/robot.h"
#include "lib/loop/step_record.h"

namespace unveil {
namespace {

// The point of a placed body nearest to o, and o's signed distance to it.
struct Nearest {
  double d{std::numeric_limits<double>::infinity()};
  Eigen::Vector3d on_body{Eigen::Vector3d::Zero()};  ///< the body's point nearest o
  Eigen::Vector3d n{Eigen::Vector3d::Zero()};        ///< unit, from o toward the body
};

// o's signed distance to a placed body (NearestOnBody's d, computed alike).
double DistanceToBody(const PlacedBody& body, const Eigen::Vector3d& o) {
  if (body.shape == BodyShape::kCapsule) {
    const Capsule& c = body.capsule;
    const double t = ClosestParameterOnSegment(c.a_W, c.b_W, o);
    return (c.a_W + t * (c.b_W - c.a_W) - o).norm() - c.radius;
  }
  return SignedDistanceToBox(body.box, o);
}

Nearest NearestOnBody(const PlacedBody& body, const Eigen::Vector3d& o) {
  Nearest r;
  if (body.shape == BodyShape::kCapsule) {
    const Capsule& c = body.capsule;
    const double t = ClosestParameterOnSegment(c.a_W, c.b_W, o);
    const Eigen::Vector3d s = c.a_W + t * (c.b_W - c.a_W);
    const Eigen::Vector3d away = s - o;
    const double length = away.norm();
    r.n = length > 1e-12 ? Eigen::Vector3d(away / length) : Eigen::Vector3d::UnitZ();
    r.d = length - c.radius;
    r.on_body = s - c.radius * r.n;
    return r;
  }
  const Box& b = body.box;
  const Eigen::Vector3d o_B = b.X_WB.inverse() * o;
  const Eigen::Vector3d clamped = o_B.cwiseMax(-b.half_extents).cwiseMin(b.half_extents);
  r.d = SignedDistanceToBox(b, o);
  r.on_body = b.X_WB * clamped;
  const Eigen::Vector3d away = r.on_body - o;
  if (away.norm() > 1e-12) {
    r.n = away.normalized();
  } else {  // inside: push out through the centre's side
    const Eigen::Vector3d out = b.X_WB.translation() - o;
    r.n = out.norm() > 1e-12 ? Eigen::Vector3d(out.normalized()) : Eigen::Vector3d::UnitZ();
  }
  return r;
}

// The body's axis-aligned box in the world, grown by `grow`.
void BoundsOf(const PlacedBody& body, double grow, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  if (body.shape == BodyShape::kCapsule) {
    const double r = body.capsule.radius + grow;
    *lo = body.capsule.a_W.cwiseMin(body.capsule.b_W) - Eigen::Vector3d::Constant(r);
    *hi = body.capsule.a_W.cwiseMax(body.capsule.b_W) + Eigen::Vector3d::Constant(r);
    return;
  }
  const Eigen::Vector3d extent = body.box.X_WB.linear().cwiseAbs() * body.box.half_extents;
  *lo = body.box.X_WB.translation() - extent - Eigen::Vector3d::Constant(grow);
  *hi = body.box.X_WB.translation() + extent + Eigen::Vector3d::Constant(grow);
}

// The arm's links: the bodies between the base and the flange.
bool IsLink(const RobotBody& body) { return body.frame >= 1 && body.frame <= 5; }

// A lower bound of NearestOnBody(body, c).d over the points c of the box
// [c0, c1]: the distance to its centre less its half diagonal, and the
// largest gap between the body's and the box's extents along a world axis.
// (lo, hi: the body's own box.)
double LowerBound(const PlacedBody& body, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                  const Eigen::Vector3d& c0, const Eigen::Vector3d& c1) {
  const double by_centre = DistanceToBody(body, 0.5 * (c0 + c1)) - 0.5 * (c1 - c0).norm();
  const double gap = (c0 - hi).cwiseMax(lo - c1).maxCoeff();
  return std::max(by_centre, gap);
}

}  // namespace

const char* ToString(UnknownSpace unknown) {
  switch (unknown) {
    case UnknownSpace::kFree:
      return "free";
    case UnknownSpace::kBlindZoneOccupied:
      return "blind";
    case UnknownSpace::kUnseenOccupied:
      return "unseen";
  }
  return "?";
}

std::optional<UnknownSpace> ParseUnknownSpace(const std::string& name) {
  for (const UnknownSpace u : {UnknownSpace::kFree, UnknownSpace::kBlindZoneOccupied, UnknownSpace::kUnseenOccupied}) {
    if (name == ToString(u)) return u;
  }
  return std::nullopt;
}

void SafetyParams::Validate() const {
  UNVEIL_THROW_UNLESS(std::isfinite(margin) && margin >= 0.0, "safety: margin must be >= 0 m, got " << margin);
  UNVEIL_THROW_UNLESS(std::isfinite(influence) && influence > margin,
                      "safety: influence must be > margin (" << margin << " m), got " << influence);
  UNVEIL_THROW_UNLESS(std::isfinite(approach_speed) && approach_speed > 0.0,
                      "safety: approach_speed must be > 0 m/s, got " << approach_speed);
  UNVEIL_THROW_UNLESS(std::isfinite(rotation_length) && rotation_length > 0.0,
                      "safety: rotation_length must be > 0 m, got " << rotation_length);
  UNVEIL_THROW_UNLESS(std::isfinite(blind_depth) && blind_depth >= 0.0,
                      "safety: blind_depth must be >= 0 m, got " << blind_depth);
  UNVEIL_THROW_UNLESS(std::isfinite(start_clearance) && start_clearance >= 0.0,
                      "safety: start_clearance must be >= 0 m, got " << start_clearance);
  UNVEIL_THROW_UNLESS(blind_half_fov_x > 0.0 && blind_half_fov_x < M_PI / 2 && blind_half_fov_y > 0.0 &&
                          blind_half_fov_y < M_PI / 2,
                      "safety: the blind zone's half angles must be in (0, 90°), got " << blind_half_fov_x << ", "
                                                                                      << blind_half_fov_y << " rad");
  UNVEIL_THROW_UNLESS(std::isfinite(self_margin) && self_margin >= 0.0 && self_influence > self_margin,
                      "safety: need 0 <= self_margin < self_influence, got " << self_margin << ", " << self_influence
                                                                             << " m");
  UNVEIL_THROW_UNLESS(std::isfinite(joint_margin) && joint_margin >= 0.0 && joint_influence > joint_margin,
                      "safety: need 0 <= joint_margin < joint_influence, got " << joint_margin << ", "
                                                                               << joint_influence << " rad");
  UNVEIL_THROW_UNLESS(std::isfinite(joint_speed) && joint_speed > 0.0,
                      "safety: joint_speed must be > 0 rad/s, got " << joint_speed);
  UNVEIL_THROW_UNLESS(max_linear_speed > 0.0 && max_angular_speed > 0.0,
                      "safety: the speed limits must be > 0, got " << max_linear_speed << ", " << max_angular_speed);
  map.Validate();
}

MapSafetyFilter::MapSafetyFilter(const Ur5eModel& model, std::vector<RobotBody> bodies, const SafetyParams& params,
                                 std::vector<SafetyPlane> planes)
    : model_(model),
      bodies_(std::move(bodies)),
      self_pairs_(SelfCollisionPairs(model_, bodies_)),
      planes_(std::move(planes)),
      params_(params),
      map_((params.Validate(), params.map)) {}

std::vector<LinearConstraint> MapSafetyFilter::Constraints(const Joints& q, double* map_clearance) const {
  std::vector<LinearConstraint> constraints;
  const SafetyParams& p = params_;
  const Jacobian6 M = JointVelocityMap(model_, q);
  const std::vector<PlacedBody> placed = PlaceBodies(model_, bodies_, q);
  const double half_voxel = 0.5 * map_.params().voxel_size;
  // The unknown voxels in the last capture's blind zone, if they count.
  std::vector<Eigen::Vector3d> blind;
  if (p.unknown != UnknownSpace::kFree && p.blind_depth > 0.0 && capture_X_WC_) {
    const Eigen::Isometry3d& X_WC = *capture_X_WC_;
    const double tx = std::tan(p.blind_half_fov_x), ty = std::tan(p.blind_half_fov_y), z = p.blind_depth;
    Eigen::Vector3d lo = X_WC.translation(), hi = lo;
    for (const double sx : {-1.0, 1.0}) {
      for (const double sy : {-1.0, 1.0}) {
        const Eigen::Vector3d corner = X_WC * Eigen::Vector3d(sx * tx * z, sy * ty * z, z);
        lo = lo.cwiseMin(corner);
        hi = hi.cwiseMax(corner);
      }
    }
    const Eigen::Isometry3d X_CW = X_WC.inverse();
    map_.ForEachUnknown(lo, hi, [&](const Eigen::Vector3d& c_W) {
      const Eigen::Vector3d c = X_CW * c_W;
      if (c.z() > 0.0 && c.z() < z && std::abs(c.x()) <= tx * c.z() && std::abs(c.y()) <= ty * c.z()) {
        blind.push_back(c_W);
      }
    });
  }
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    if (bodies_[b].fixed()) continue;
    Nearest nearest;
    const auto consider = [&](const Eigen::Vector3d& o) {
      Nearest r = NearestOnBody(placed[b], o);
      r.d -= half_voxel;
      if (r.d < nearest.d) nearest = r;
    };
    Eigen::Vector3d lo, hi;
    BoundsOf(placed[b], p.influence + half_voxel, &lo, &hi);
    map_.ForEachOccupied(lo, hi, [&](const Eigen::Vector3d& o, bool) { consider(o); });
    for (const Eigen::Vector3d& o : blind) consider(o);
    if (p.unknown == UnknownSpace::kUnseenOccupied && IsLink(bodies_[b])) {
      Eigen::Vector3d body_lo, body_hi;
      BoundsOf(placed[b], 0.0, &body_lo, &body_hi);
      const VoxelMap::NearestVoxel unseen = map_.NearestUnseen(
          lo, hi, std::min(nearest.d, p.influence) + half_voxel,
          [&](const Eigen::Vector3d& c0, const Eigen::Vector3d& c1) {
            return LowerBound(placed[b], body_lo, body_hi, c0, c1);
          },
          [&](const Eigen::Vector3d& c) { return DistanceToBody(placed[b], c); });
      if (unseen.index >= 0) consider(map_.Center(unseen.index));
    }
    if (!(nearest.d < p.influence)) continue;
    least = std::min(least, nearest.d);
    LinearConstraint c;
    // ḋ = nᵀ J_c M V ≥ −ξ (d − d_s) / (d_i − d_s).
    c.g = (nearest.n.transpose() * PointJacobian(model_, q, bodies_[b].frame, nearest.on_body) * M).transpose();
    c.h = -p.approach_speed * (nearest.d - p.margin) / (p.influence - p.margin);
    constraints.push_back(std::move(c));
  }
  // The arm's pairs: ḋ = nᵀ (v_a − v_b), n from b's nearest point to a's.
  for (const auto& [i, j] : self_pairs_) {
    const PlacedBody& a = placed[static_cast<std::size_t>(i)];
    const PlacedBody& b = placed[static_cast<std::size_t>(j)];
    const BodyWitness w = NearestPoints(a, b);
    if (!(w.d < p.self_influence)) continue;
    const Eigen::Matrix<double, 3, 6> J_rel =
        PointJacobian(model_, q, bodies_[static_cast<std::size_t>(i)].frame, w.on_a) -
        PointJacobian(model_, q, bodies_[static_cast<std::size_t>(j)].frame, w.on_b);
    constraints.push_back({(w.n.transpose() * J_rel * M).transpose(),
                           -p.approach_speed * (w.d - p.self_margin) / (p.self_influence - p.self_margin)});
  }
  // The planes: ḋ = nᵀ v_c of the body's point nearest each.
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    if (bodies_[b].fixed()) continue;
    for (const SafetyPlane& plane : planes_) {
      const PlaneWitness w = NearestToPlane(placed[b], plane);
      if (!(w.d < p.influence)) continue;
      constraints.push_back(
          {(plane.normal_W.transpose() * PointJacobian(model_, q, bodies_[b].frame, w.on_body) * M).transpose(),
           -p.approach_speed * (w.d - p.margin) / (p.influence - p.margin)});
    }
  }
  // The joints near a position limit: q̇_i = M_i V kept from running into it.
  for (int i = 0; i < 6; ++i) {
    const double room_up = model_.q_max[i] - q[i], room_down = q[i] - model_.q_min[i];
    const double span = p.joint_influence - p.joint_margin;
    if (room_up < p.joint_influence) {
      constraints.push_back({-M.row(i).transpose(), -p.joint_speed * (room_up - p.joint_margin) / span});
    }
    if (room_down < p.joint_influence) {
      constraints.push_back({M.row(i).transpose(), -p.joint_speed * (room_down - p.joint_margin) / span});
    }
  }
  if (map_clearance != nullptr) *map_clearance = least;
  return constraints;
}

void MapSafetyFilter::Sweep(const Joints& q) {
  if (params_.unknown != UnknownSpace::kUnseenOccupied) return;
  // The first step takes the start's neighbourhood; later ones the voxels
  // each body overlaps, once it has moved a quarter voxel since its last
  // sweep (any point of it: a capsule's ends; a box's centre and its
  // corners' turn).
  const double voxel = map_.params().voxel_size;
  const bool start = swept_.empty();
  const double grow = start ? params_.start_clearance : 0.5 * std::sqrt(3.0) * voxel;
  const std::vector<PlacedBody> placed = PlaceBodies(model_, bodies_, q);
  if (start) swept_ = placed;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    if (bodies_[b].fixed()) continue;
    const PlacedBody &now = placed[b], &then = swept_[b];
    const double moved =
        now.shape == BodyShape::kCapsule
            ? std::max((now.capsule.a_W - then.capsule.a_W).norm(), (now.capsule.b_W - then.capsule.b_W).norm())
            : (now.box.X_WB.translation() - then.box.X_WB.translation()).norm() +
                  (now.box.X_WB.linear() - then.box.X_WB.linear()).norm() * now.box.half_extents.norm();
    if (!start && moved < 0.25 * voxel) continue;
    swept_[b] = now;
    Eigen::Vector3d lo, hi;
    BoundsOf(now, grow, &lo, &hi);
    map_.Sweep(lo, hi, [&](const Eigen::Vector3d& c) { return DistanceToBody(now, c) <= grow; });
  }
}

Twist MapSafetyFilter::FilterAt(const Twist& V_C, const Joints& q) {
  Sweep(q);
  SafetyStep step;
  std::vector<LinearConstraint> constraints = Constraints(q, &step.map_clearance);
  step.constraints = static_cast<int>(constraints.size());
  // In u = [v; ρω] the norm is Euclidean: g_u = [g_v; g_ω / ρ].
  const double rho = params_.rotation_length;
  for (LinearConstraint& c : constraints) c.g.tail<3>() /= rho;
  Eigen::VectorXd u0(6);
  u0 << V_C.head<3>(), rho * V_C.tail<3>();
  const ProjectionResult solved = ProjectOntoConstraints(u0, constraints);
  Twist V = Twist::Zero();
  step.feasible = solved.feasible;
  if (solved.feasible && solved.active.empty()) {
    V = V_C;  // nothing binds: exactly the controller's twist
  } else if (solved.feasible) {
    V << solved.x.head<3>(), solved.x.tail<3>() / rho;
    step.active = static_cast<int>(solved.active.size());
    // The speed limits, by one factor (the constraints that only slow an
    // approach still hold when scaled down).
    const double scale = std::min({1.0, params_.max_linear_speed / std::max(V.head<3>().norm(), 1e-300),
                                   params_.max_angular_speed / std::max(V.tail<3>().norm(), 1e-300)});
    V *= scale;
  }
  if (!V.allFinite()) V.setZero();
  step.twist = V;
  step.changed = V != V_C;
  last_ = step;
  return V;
}

Twist MapSafetyFilter::Filter(const Twist& V_C, const Robot& robot) {
  const std::optional<Joints> q = robot.joints();
  if (!q) {
    last_ = SafetyStep();
    last_.twist = V_C;
    return V_C;
  }
  return FilterAt(V_C, *q);
}

void MapSafetyFilter::Record(StepRecord* record) const { record->safety = last_; }

}  // namespace unveil
