#include "sim/study/start_pose.h"

#include <cmath>

#include <opencv2/core.hpp>

#include "lib/common/check.h"
#include "lib/robot/ur5e.h"
#include "lib/robot/ur5e_bodies.h"
#include "sim/raycast_camera.h"
#include "sim/scene_collision.h"
#include "sim/sphere_scenes.h"

namespace unveil {

void StartPoseRange::Validate() const {
  UNVEIL_THROW_UNLESS(distance_min > 0.0 && distance_max >= distance_min && distance_max <= 2.0,
                      "start distance must be 0 < min <= max <= 2 m, got [" << distance_min << ", " << distance_max
                                                                               << "]");
  UNVEIL_THROW_UNLESS(angle_max_deg >= 0.0 && angle_max_deg <= 90.0,
                      "start angle must be in [0, 90] deg, got " << angle_max_deg);
  UNVEIL_THROW_UNLESS(!direction || (direction->allFinite() && direction->norm() > 0.0),
                      "start direction must be a non-zero vector");
  UNVEIL_THROW_UNLESS(visible_max > 0.0 && visible_max <= 1.0,
                      "start visible fraction must be in (0, 1], got " << visible_max);
  UNVEIL_THROW_UNLESS(tries >= 1, "start tries must be >= 1, got " << tries);
}

namespace {

// The camera at p_W looking at target_W, turned from `R_start` (the
// scene's start camera) by the least rotation that takes its optical axis
// there: the start's roll, and joints near the scene's start joints.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& p_W, const Eigen::Vector3d& target_W, const Eigen::Matrix3d& R_start) {
  const Eigen::Vector3d z = (target_W - p_W).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond::FromTwoVectors(R_start.col(2), z).toRotationMatrix() * R_start;
  X.translation() = p_W;
  return X;
}

// A unit vector within `angle` of `axis`, uniform on that cap.
Eigen::Vector3d InCone(const Eigen::Vector3d& axis, double angle, SceneRandom* random) {
  const double cos_min = std::cos(angle);
  const double c = cos_min + (1.0 - cos_min) * random->Uniform(0.0, 1.0);
  const double phi = random->Uniform(0.0, 2.0 * M_PI), s = std::sqrt(std::max(0.0, 1.0 - c * c));
  const Eigen::Vector3d a = axis.normalized();
  const Eigen::Vector3d u = (std::abs(a.z()) < 0.9 ? a.cross(Eigen::Vector3d::UnitZ()) : a.cross(Eigen::Vector3d::UnitX())).normalized();
  const Eigen::Vector3d v = a.cross(u);
  return c * a + s * (std::cos(phi) * u + std::sin(phi) * v);
}

}  // namespace

DrawnStart DrawStartPose(const SceneDescription& scene, const StartPoseRange& range, std::uint64_t seed) {
  range.Validate();
  const Ur5eModel robot = RobotOf(scene);
  const Eigen::Vector3d centre = scene.roi_center_W;
  const Eigen::Isometry3d X_WC_start = CameraPose(robot, scene.start_joints);
  const Eigen::Vector3d axis = range.direction.value_or(X_WC_start.translation() - centre).normalized();
  RaycastCamera camera(scene.geometry, scene.camera);
  RaycastCamera alone(OoiPart(scene.geometry), scene.camera);
  const SceneCollision solids(scene.geometry);
  const std::vector<RobotBody> bodies = Ur5eBodies(robot, scene.bodies);
  const std::vector<std::pair<int, int>> self_pairs = SelfCollisionPairs(robot, bodies);
  SceneRandom random(seed * 0xD1B54A32D192ED03ULL + 17);
  for (int k = 1; k <= range.tries; ++k) {
    const Eigen::Vector3d d = InCone(axis, range.angle_max_deg * M_PI / 180.0, &random);
    const double distance = random.Uniform(range.distance_min, range.distance_max);
    const Eigen::Isometry3d X_WC = LookAt(centre + distance * d, centre, X_WC_start.linear());
    const auto q = SolveCameraPose(robot, X_WC, scene.start_joints);
    if (!q) continue;
    // The arm clear of itself and of everything, leaves too: a run starts
    // where an operator would put the arm, and the accounting counts only
    // what the controller did.
    const ContactStep contact = ContactAt(solids, robot, bodies, self_pairs, *q);
    if (contact.Collision() || contact.Clearance(ObjectClass::kLeaf) <= 0.0) continue;
    const RenderedFrame seen = camera.Render(X_WC), unoccluded = alone.Render(X_WC);
    const int ooi = cv::countNonZero(seen.ooi_mask), all = cv::countNonZero(unoccluded.ooi_mask);
    // Not inside the plant: the centre pixel's surface no nearer than 5 cm.
    const float centre_depth = seen.depth.at<float>(seen.depth.rows / 2, seen.depth.cols / 2);
    if (all == 0 || (centre_depth > 0.0f && centre_depth < 0.05f)) continue;
    const double fraction = static_cast<double>(ooi) / all;
    if (fraction > range.visible_max) continue;
    return {*q, fraction, k};
  }
  UNVEIL_THROW_UNLESS(false, scene.path << ": no start pose of " << range.tries << " drawn (seed " << seed
                                        << ", distance [" << range.distance_min << ", " << range.distance_max
                                        << "] m, within " << range.angle_max_deg
                                        << " deg) is reachable, clear of the plant and of the arm itself, with the OOI at most "
                                        << range.visible_max << " visible");
  return {};
}

}  // namespace unveil
