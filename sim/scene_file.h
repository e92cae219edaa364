#pragma once
/// @file
/// Scene files (data/scenes/*.yaml): the solid primitives of a simulated
/// scene, the ROI, the robot's base and start joints, and the camera. Every
/// error names the file, the line and the field:
///   "data/scenes/vine.yaml:41: primitives[3] 'leaf_1': radius must be > 0, got -1"
///
/// Format (lengths in metres, angles in degrees, colours RGB in [0, 1]):
///   roi: {center: [x, y, z], radius: r}
///   robot: {base: {position: [x, y, z], rpy: [r, p, y]}, start_joints: [q1, ..., q6],
///           tool: {radius: 0.02, length: 0.06}}   # a capsule on the flange; length 0: none
///   camera: {mount: {position: [...], rpy: [...]},    # the camera in the flange frame
///            width: 1280, height: 720, fx: 910, fy: 910, cx: 640, cy: 360,
///            stride: 5, depth_noise: 0, color_noise: 0, seed: 1,
///            min_depth: 0.1, max_depth: 3,
///            engine: analytic}  # or embree, or bullet (the reference); the
///                               # default: analytic, embree with meshes
///   primitives:
///     - {name: stalk, shape: cylinder, position: [...], rpy: [...], radius: 0.004,
///        half_length: 0.02, color: [0.85, 0.05, 0.05], ooi: true,
///        class: rigid}    # leaf, rigid, fruit, ooi or env, for the collision
///                         # accounting (lib/loop/contact.h); by default the
///                         # OOI's is ooi, a disc's leaf, any other's rigid
///   shapes and their size fields: sphere (radius), box (half_extents: [x, y, z]),
///   cylinder and capsule (radius, half_length; axis z), disc (semi_axes: [a, b];
///   a flat ellipse in its xy plane, for leaves).
///   meshes:                 # triangle meshes (sim/mesh_file.h: formats, units, cuts)
///     - {name: plant, file: plant.dae,   # relative to the scene file's folder
///        position: [...], rpy: [...], scale: 1, ooi: false, invert_opacity: false,
///        class: rigid,    # every material's; by default a cut one's leaf
///        materials: [{match: "frt", ooi: true, class: fruit, color: [0.8, 0.1, 0.1]}]}
///   A scene has primitives, meshes or both, and some OOI among them.
/// rpy is roll, pitch, yaw about fixed x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sim/raycast_camera.h"
#include "sim/scene_geometry.h"
#include "lib/robot/ur5e.h"
#include "lib/robot/ur5e_bodies.h"

namespace unveil {

struct SceneDescription {
  std::string path;
  SceneGeometry geometry;
  Eigen::Vector3d roi_center_W{Eigen::Vector3d::Zero()};
  double roi_radius{0.5};
  Eigen::Isometry3d X_WB{Eigen::Isometry3d::Identity()};  ///< robot base
  Joints start_joints{Joints::Zero()};                    ///< rad
  Eigen::Isometry3d X_EC{Eigen::Isometry3d::Identity()};  ///< camera mount
  Ur5eBodyParams bodies;  ///< the tool on the flange (the collision model)
  std::vector<SafetyPlane> safety_planes;  ///< the cell's known surfaces (RobotCell::planes)
  RaycastCameraParams camera;
};

/// Where a long load says what it is doing: one line per step, no newline.
using LoadProgress = std::function<void(const std::string&)>;

/// A LoadProgress that writes "PROGRAM: LINE" to stderr.
LoadProgress StderrProgress(const std::string& program);

/// A file of this size or more (the scene file, or a mesh file) is a long
/// step: its reading is reported to the LoadProgress, before and after. (A
/// scene file holds about 10^4 primitives per MB and reads at about 0.7 s
/// per MB; a binary PLY of 4 MiB is about 2·10^5 triangles.)
constexpr std::uintmax_t kLongLoadBytes = std::uintmax_t{4} << 20;

/// Reads and validates a scene file; throws InputError (file:line: field).
/// The long steps are reported to `progress` if given.
SceneDescription LoadSceneFile(const std::string& path, const LoadProgress& progress = {});

/// The robot model of a scene: the UR5e with the scene's base and mount.
Ur5eModel RobotOf(const SceneDescription& scene);

}  // namespace unveil
