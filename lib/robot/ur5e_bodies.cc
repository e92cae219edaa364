#include "lib/robot/ur5e_bodies.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <utility>

#include "lib/common/check.h"

namespace unveil {
namespace {

// UR's lateral offsets along the joint axes (m): the upper arm's plane, the
// forearm's plane.
constexpr double kShoulderOffset = 0.138;
constexpr double kForearmOffset = 0.007;

RobotBody CapsuleOn(const std::string& name, int frame, const Eigen::Vector3d& a_F, const Eigen::Vector3d& b_F,
                    double radius) {
  RobotBody body;
  body.name = name;
  body.frame = frame;
  body.shape = BodyShape::kCapsule;
  body.a_F = a_F;
  body.b_F = b_F;
  body.radius = radius;
  return body;
}

}  // namespace

void ValidateBodyParams(const Ur5eBodyParams& params) {
  UNVEIL_THROW_UNLESS(std::isfinite(params.tool_radius) && params.tool_radius > 0.0,
                      "robot: tool: radius must be > 0 m, got " << params.tool_radius);
  UNVEIL_THROW_UNLESS(std::isfinite(params.tool_length) && params.tool_length >= 0.0,
                      "robot: tool: length must be >= 0 m, got " << params.tool_length);
  UNVEIL_THROW_UNLESS(std::isfinite(params.mount_radius) && params.mount_radius > 0.0,
                      "robot: mount_radius must be > 0 m, got " << params.mount_radius);
  UNVEIL_THROW_UNLESS(params.camera_half_extents.allFinite() && (params.camera_half_extents.array() > 0.0).all(),
                      "robot: camera_half_extents must be > 0 m, got " << params.camera_half_extents.transpose());
  UNVEIL_THROW_UNLESS(params.camera_center_C.allFinite(),
                      "robot: camera_center must be finite, got " << params.camera_center_C.transpose());
}

std::vector<RobotBody> Ur5eBodies(const Ur5eModel& model, const Ur5eBodyParams& params) {
  ValidateBodyParams(params);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  std::vector<RobotBody> bodies;
  bodies.push_back(CapsuleOn("base", 0, 0.080 * z, 0.160 * z, 0.075));
  // Frame 1 sits on the shoulder's axis where it meets the base's; its z is
  // joint 2's axis, the lateral direction of the upper arm.
  bodies.push_back(CapsuleOn("shoulder", 1, Eigen::Vector3d::Zero(), kShoulderOffset * z, 0.075));
  // Frame 2 is the elbow (a2 < 0: the shoulder at −a2 along its x).
  const double upper = -model.a[1], fore = -model.a[2];
  bodies.push_back(CapsuleOn("upper_arm", 2, Eigen::Vector3d(upper, 0, kShoulderOffset),
                             Eigen::Vector3d(0, 0, kShoulderOffset), 0.060));
  bodies.push_back(CapsuleOn("elbow", 2, kForearmOffset * z, kShoulderOffset * z, 0.060));
  // Frame 3 is wrist 1's axis point (a3 < 0: the elbow at −a3 along its x).
  bodies.push_back(CapsuleOn("forearm", 3, Eigen::Vector3d(fore, 0, kForearmOffset),
                             Eigen::Vector3d(0, 0, kForearmOffset), 0.050));
  bodies.push_back(CapsuleOn("wrist_1", 3, kForearmOffset * z, model.d[3] * z, 0.045));
  // Frame 4 sits on wrist 2's axis (its z), d5 before frame 5.
  bodies.push_back(CapsuleOn("wrist_2", 4, Eigen::Vector3d::Zero(), model.d[4] * z, 0.045));
  // Frame 5 on wrist 3's axis, d6 before the flange: the cap ends on the flange.
  const double wrist_3_radius = 0.045;
  bodies.push_back(CapsuleOn("wrist_3", 5, Eigen::Vector3d::Zero(),
                             std::max(0.0, model.d[5] - wrist_3_radius) * z, wrist_3_radius));
  // On the flange (frame 6 = E).
  // The mount ends on the camera's back face (its cap inside the body).
  const Eigen::Vector3d back_C = params.camera_center_C - Eigen::Vector3d(0, 0, params.camera_half_extents.z());
  bodies.push_back(CapsuleOn("mount", 6, Eigen::Vector3d::Zero(), model.X_EC * back_C, params.mount_radius));
  RobotBody camera;
  camera.name = "camera";
  camera.frame = 6;
  camera.shape = BodyShape::kBox;
  camera.X_FB = model.X_EC * Eigen::Translation3d(params.camera_center_C);
  camera.half_extents = params.camera_half_extents;
  bodies.push_back(camera);
  if (params.tool_length > 0.0) {
    // A capsule whose rounded tip ends tool_length from the flange's face.
    const double r = params.tool_radius;
    const double start = std::min(r, params.tool_length / 2), end = std::max(start, params.tool_length - r);
    bodies.push_back(CapsuleOn("tool", 6, start * z, end * z, r));
  }
  return bodies;
}

std::vector<PlacedBody> PlaceBodies(const Ur5eModel& model, const std::vector<RobotBody>& bodies, const Joints& q) {
  const std::array<Eigen::Isometry3d, 7> X = LinkFrames(model, q);
  std::vector<PlacedBody> placed(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const RobotBody& body = bodies[i];
    const Eigen::Isometry3d& X_WF = X[static_cast<std::size_t>(body.frame)];
    placed[i].shape = body.shape;
    if (body.shape == BodyShape::kCapsule) {
      placed[i].capsule = {X_WF * body.a_F, X_WF * body.b_F, body.radius};
    } else {
      placed[i].box = {X_WF * body.X_FB, body.half_extents};
    }
  }
  return placed;
}

double SignedDistance(const PlacedBody& a, const PlacedBody& b) {
  if (a.shape == BodyShape::kCapsule && b.shape == BodyShape::kCapsule) return SignedDistance(a.capsule, b.capsule);
  if (a.shape == BodyShape::kCapsule) return SignedDistance(a.capsule, b.box);
  if (b.shape == BodyShape::kCapsule) return SignedDistance(b.capsule, a.box);
  throw std::logic_error("SignedDistance: two boxes (the robot model has one)");
}

PlaneWitness NearestToPlane(const PlacedBody& body, const SafetyPlane& plane) {
  const Eigen::Vector3d& n = plane.normal_W;
  PlaneWitness w;
  if (body.shape == BodyShape::kCapsule) {
    const Capsule& c = body.capsule;
    const double height_a = n.dot(c.a_W - plane.point_W), height_b = n.dot(c.b_W - plane.point_W);
    const Eigen::Vector3d low =
        height_a < height_b ? c.a_W : height_b < height_a ? c.b_W : Eigen::Vector3d(0.5 * (c.a_W + c.b_W));
    w.d = std::min(height_a, height_b) - c.radius;
    w.on_body = low - c.radius * n;
    return w;
  }
  const Box& b = body.box;
  w.on_body = b.X_WB.translation();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d axis = b.X_WB.linear().col(i);
    const double along = n.dot(axis);
    if (along != 0.0) w.on_body -= (along > 0.0 ? 1.0 : -1.0) * b.half_extents[i] * axis;
  }
  w.d = n.dot(w.on_body - plane.point_W);
  return w;
}

BodyWitness NearestPoints(const PlacedBody& a, const PlacedBody& b) {
  if (a.shape == BodyShape::kBox && b.shape == BodyShape::kBox) {
    throw std::logic_error("NearestPoints: two boxes (the robot model has one)");
  }
  if (a.shape == BodyShape::kBox) {  // solve it the other way round
    BodyWitness w = NearestPoints(b, a);
    std::swap(w.on_a, w.on_b);
    w.n = -w.n;
    return w;
  }
  const Capsule& ca = a.capsule;
  Eigen::Vector3d axis_a, axis_b;  // the axis point of a, and b's nearest point to it (b's axis or box)
  double radius_b = 0.0;
  if (b.shape == BodyShape::kCapsule) {
    double s = 0.0, t = 0.0;
    ClosestPointsOfSegments(ca.a_W, ca.b_W, b.capsule.a_W, b.capsule.b_W, &s, &t);
    axis_a = ca.a_W + s * (ca.b_W - ca.a_W);
    axis_b = b.capsule.a_W + t * (b.capsule.b_W - b.capsule.a_W);
    radius_b = b.capsule.radius;
  } else {
    double t = 0.0;
    SegmentBoxSignedDistance(ca.a_W, ca.b_W, b.box, &t);
    axis_a = ca.a_W + t * (ca.b_W - ca.a_W);
    const Eigen::Vector3d p_B = b.box.X_WB.inverse() * axis_a;
    axis_b = b.box.X_WB * p_B.cwiseMax(-b.box.half_extents).cwiseMin(b.box.half_extents);
  }
  BodyWitness w;
  const Eigen::Vector3d apart = axis_a - axis_b;
  const double length = apart.norm();
  if (length > 1e-12) {
    w.n = apart / length;
  } else if (b.shape == BodyShape::kBox) {  // the axis inside the box: out through its centre's side
    const Eigen::Vector3d out = axis_a - b.box.X_WB.translation();
    w.n = out.norm() > 1e-12 ? Eigen::Vector3d(out.normalized()) : Eigen::Vector3d::UnitZ();
  }
  w.d = b.shape == BodyShape::kCapsule ? length - ca.radius - radius_b : SignedDistance(ca, b.box);
  w.on_a = axis_a - ca.radius * w.n;
  w.on_b = axis_b + radius_b * w.n;
  return w;
}

std::vector<std::pair<int, int>> SelfCollisionPairs(const Ur5eModel& model, const std::vector<RobotBody>& bodies) {
  const std::vector<PlacedBody> stretched = PlaceBodies(model, bodies, Joints::Zero());
  std::vector<std::vector<PlacedBody>> samples;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (int k = 0; k < 64; ++k) {
    Joints q;
    for (int i = 0; i < 6; ++i) q[i] = angle(rng);
    samples.push_back(PlaceBodies(model, bodies, q));
  }
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    for (std::size_t j = i + 1; j < bodies.size(); ++j) {
      if (std::abs(bodies[i].frame - bodies[j].frame) <= 1) continue;
      if (bodies[i].shape == BodyShape::kBox && bodies[j].shape == BodyShape::kBox) continue;
      const double at_zero = SignedDistance(stretched[i], stretched[j]);
      if (at_zero < 1e-3) continue;
      double lo = at_zero, hi = at_zero;
      for (const auto& placed : samples) {
        const double d = SignedDistance(placed[i], placed[j]);
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
      if (hi - lo < 1e-3) continue;
      pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
  }
  return pairs;
}

}  // namespace unveil
