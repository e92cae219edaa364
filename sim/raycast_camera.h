#pragma once
/// @file
/// An RGB-D camera simulated by ray casts: a pinhole model (a RealSense D435
/// colour stream by default) that renders, for a camera pose, a BGR image
/// with Lambert shading (the light at the camera), a depth image in metres
/// and the ground-truth OOI mask.
///
/// Three engines give the hits (the shading, labels and noise are shared):
/// - kAnalytic (RaycastCameraParams' default; scene files of primitives
///   alone): Bullet's broadphase tree (btDbvt) of the primitives' bounding
///   boxes gives, for each tile of 16x16 rays, the primitives the tile's
///   frustum can meet; each ray is then intersected exactly, in double
///   precision, with those (sphere, box, cylinder, capsule: closed solids;
///   the elliptic leaf: a zero-thickness disc, both faces). A ray that
///   starts inside a solid hits it at its origin. Primitives only.
/// - kEmbree (scene files with meshes): Intel Embree (sim/embree_scene.h),
///   triangle meshes with their textures and alpha cuts, and the primitives
///   intersected as kAnalytic does; 4x4 blocks of a tile as 16-ray packets.
/// - kBullet (the reference): btCollisionWorld::rayTest with the exact GJK
///   convex cast, one collision world per thread (Bullet is not thread-safe
///   for rayTest on one world), single precision; its leaves are fans of 32
///   triangles inscribed in the ellipse; meshes as btBvhTriangleMeshShape,
///   the alpha cut in the ray callback.
/// kAnalytic and kEmbree give the same images of primitives
/// (test/embree_scene_test.cc); kEmbree and kBullet the same of the test
/// plant (test/mesh_scene_test.cc); kAnalytic and kBullet agree except at
/// silhouettes and leaf rims (the 32-gon against the ellipse; Bullet's
/// collision margins round the edges of boxes and cylinders):
/// test/raycast_camera_test.cc bounds the difference.
/// Each thread renders its own tiles (rows for kBullet).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "lib/perception/intrinsics.h"
#include "sim/scene_geometry.h"

namespace unveil {

enum class RayEngine { kAnalytic, kBullet, kEmbree };

/// "analytic", "bullet" or "embree", as scene files and --camera-engine
/// spell them; nothing for another word.
std::optional<RayEngine> ParseRayEngine(const std::string& name);
const char* RayEngineName(RayEngine engine);
/// "analytic, bullet or embree", for messages and help.
std::string RayEngineChoices();

struct RaycastCameraParams {
  CameraIntrinsics intrinsics{910.0, 910.0, 640.0, 360.0, 0.001};  ///< full resolution
  int width{1280};
  int height{720};
  int stride{1};  ///< render every stride-th pixel (5: the paper's 256x144)
  double min_depth{0.1};  ///< m; nearer hits have depth 0, as a RealSense
  double max_depth{3.0};  ///< m; rays end here, farther is depth 0
  double ambient{0.3};    ///< Lambert: colour · (ambient + (1 − ambient)·cos)
  Eigen::Vector3d background_rgb{0.75, 0.8, 0.85};
  double depth_noise{0.0};  ///< σ of depth noise = depth_noise · z² (m)
  double color_noise{0.0};  ///< σ of colour noise (8-bit levels)
  unsigned seed{1};
  int threads{0};  ///< 0: one per core
  RayEngine engine{RayEngine::kAnalytic};
  void Validate() const;
};

struct RenderedFrame {
  cv::Mat bgr;       ///< CV_8UC3
  cv::Mat depth;     ///< CV_32FC1, metres along the optical axis; 0 = no return
  cv::Mat ooi_mask;  ///< CV_8UC1, 255 where an OOI primitive is seen (ground truth)
  CameraIntrinsics intrinsics;  ///< of these (strided) images
};

class RaycastCamera {
 public:
  /// Throws InputError for a bad parameter or primitive, or for meshes
  /// given to an engine that does not render them.
  RaycastCamera(const SceneGeometry& geometry, const RaycastCameraParams& params);
  /// A scene of primitives alone.
  RaycastCamera(const std::vector<Primitive>& primitives, const RaycastCameraParams& params)
      : RaycastCamera(SceneGeometry(primitives), params) {}
  /// Throws InputError when params' engine cannot render `geometry` (meshes
  /// need kEmbree or kBullet).
  static void CheckEngine(const SceneGeometry& geometry, const RaycastCameraParams& params);
  ~RaycastCamera();
  RaycastCamera(const RaycastCamera&) = delete;
  RaycastCamera& operator=(const RaycastCamera&) = delete;

  /// Renders the view from camera pose X_WC (camera z forward, x right, y down).
  /// Noise, when on, is seeded by (seed, frame number): runs are repeatable.
  RenderedFrame Render(const Eigen::Isometry3d& X_WC);

  const RaycastCameraParams& params() const { return params_; }
  int threads() const;

 private:
  struct Impl;
  RaycastCameraParams params_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace unveil
