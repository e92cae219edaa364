#include "sim/raycast_camera.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <thread>

#include <BulletCollision/BroadphaseCollision/btDbvt.h>
#include <opencv2/core.hpp>

#include "lib/common/check.h"
#include "sim/embree_scene.h"
#include "sim/primitive_intersect.h"
#include "sim/scene_world.h"

namespace unveil {

std::optional<RayEngine> ParseRayEngine(const std::string& name) {
  if (name == "analytic") return RayEngine::kAnalytic;
  if (name == "bullet") return RayEngine::kBullet;
  if (name == "embree") return RayEngine::kEmbree;
  return std::nullopt;
}

const char* RayEngineName(RayEngine engine) {
  switch (engine) {
    case RayEngine::kAnalytic: return "analytic";
    case RayEngine::kBullet: return "bullet";
    case RayEngine::kEmbree: return "embree";
  }
  return "analytic";
}

std::string RayEngineChoices() {
  return ListOfChoices({RayEngineName(RayEngine::kAnalytic), RayEngineName(RayEngine::kBullet),
                        RayEngineName(RayEngine::kEmbree)});
}

void RaycastCameraParams::Validate() const {
  intrinsics.Validate();
  UNVEIL_THROW_UNLESS(width >= 1 && height >= 1, "camera size must be >= 1x1, got " << width << "x" << height);
  UNVEIL_THROW_UNLESS(stride >= 1, "camera stride must be >= 1, got " << stride);
  UNVEIL_THROW_UNLESS(min_depth >= 0.0 && max_depth > min_depth,
                      "camera depth range must be 0 <= min < max, got [" << min_depth << ", " << max_depth << "]");
  UNVEIL_THROW_UNLESS(ambient >= 0.0 && ambient <= 1.0, "camera ambient must be in [0, 1], got " << ambient);
  UNVEIL_THROW_UNLESS(depth_noise >= 0.0 && color_noise >= 0.0, "camera noise must be >= 0");
  UNVEIL_THROW_UNLESS(threads >= 0, "camera threads must be >= 0, got " << threads);
}

namespace {

constexpr int kTile = 16;  // rays per tile side (the analytic engine)

struct Hit {
  double fraction{primitive_intersect::kInf};  // along the ray's segment, in [0, 1]
  Eigen::Vector3d normal_W{Eigen::Vector3d::Zero()};
  int primitive{-1};  // kAnalytic, kBullet: the primitive hit
  bool found{false};
  Eigen::Vector3d color_rgb{Eigen::Vector3d::Zero()};
  bool ooi{false};
};

btVector3 ToBtVector(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z()));
}

// Collects the primitive indices of the leaves a frustum query meets.
struct CollectLeaves : btDbvt::ICollide {
  explicit CollectLeaves(std::vector<int>* out) : leaves(out) {}
  void Process(const btDbvtNode* leaf) override {
    leaves->push_back(static_cast<int>(reinterpret_cast<std::intptr_t>(leaf->data)));
  }
  std::vector<int>* leaves;
};

// The primitives whose boxes meet the convex region n_i·x + offset_i ≥ 0.
// (Bullet's classification of a box against a plane sets its two corners in
// a switch that GCC cannot see is exhaustive.)
#pragma GCC diagnostic push
#if defined(__GNUC__) && !defined(__clang__)  // (clang has no such warning)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
__attribute__((noinline)) void LeavesInRegion(const btDbvt& tree, const btVector3* normals, const btScalar* offsets,
                                              int count, std::vector<int>* leaves) {
  leaves->clear();
  CollectLeaves collect(leaves);
  btDbvt::collideKDOP(tree.m_root, normals, offsets, count, collect);
}
#pragma GCC diagnostic pop

// The primitives that may meet the rays of a tile, the pixels whose rays
// (camera frame, z = 1) span [lo, hi]: the tile's frustum, four planes
// through the camera centre and the far plane, normals inward (n·x +
// offset ≥ 0 inside), padded for the tree's single precision.
void TileCandidates(const btDbvt& tree, const Eigen::Isometry3d& X_WC, double z_max, const Eigen::Vector3d& lo,
                    const Eigen::Vector3d& hi, std::vector<int>* candidates) {
  const Eigen::Vector3d& p_WC = X_WC.translation();
  const Eigen::Vector3d n_C[5] = {{1, 0, -lo.x()}, {-1, 0, hi.x()}, {0, 1, -lo.y()}, {0, -1, hi.y()}, {0, 0, -1}};
  btVector3 normals[5];
  btScalar offsets[5];
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d n_W = X_WC.linear() * n_C[i].normalized();
    const double offset = i < 4 ? 0.0 : z_max;
    normals[i] = ToBtVector(n_W);
    offsets[i] = static_cast<btScalar>(offset - n_W.dot(p_WC) + 1e-5 + 1e-6 * p_WC.cwiseAbs().maxCoeff());
  }
  LeavesInRegion(tree, normals, offsets, 5, candidates);
}

// An image of the camera at its stride, background everywhere: pixel
// (u', v') of the strided image is pixel (s·u', s·v') of the full one.
RenderedFrame BlankFrame(const RaycastCameraParams& params) {
  const int s = params.stride;
  const int cols = (params.width + s - 1) / s, rows = (params.height + s - 1) / s;
  RenderedFrame frame;
  frame.bgr = cv::Mat(rows, cols, CV_8UC3);
  frame.depth = cv::Mat(rows, cols, CV_32FC1, cv::Scalar(0));
  frame.ooi_mask = cv::Mat(rows, cols, CV_8UC1, cv::Scalar(0));
  frame.intrinsics = params.intrinsics;
  frame.intrinsics.fx /= s;
  frame.intrinsics.fy /= s;
  frame.intrinsics.cx /= s;
  frame.intrinsics.cy /= s;
  return frame;
}

// The camera's seeded depth and colour noise on frame `frame_number` (after
// the threads, so that a run is repeatable).
void AddNoise(const RaycastCameraParams& params, long long frame_number, RenderedFrame* frame) {
  if (!(params.depth_noise > 0.0 || params.color_noise > 0.0)) return;
  cv::RNG rng(static_cast<std::uint64_t>(params.seed) * 1000003ULL + static_cast<std::uint64_t>(frame_number));
  for (int r = 0; r < frame->depth.rows; ++r) {
    float* depth = frame->depth.ptr<float>(r);
    cv::Vec3b* color = frame->bgr.ptr<cv::Vec3b>(r);
    for (int c = 0; c < frame->depth.cols; ++c) {
      if (params.depth_noise > 0.0 && depth[c] > 0.0f) {
        const double z = depth[c];
        const double noisy = z + rng.gaussian(params.depth_noise * z * z);
        // Noise does not carry a return out of the depth range: 0 there, as a RealSense.
        depth[c] = noisy >= params.min_depth && noisy <= params.max_depth ? static_cast<float>(noisy) : 0.0f;
      }
      if (params.color_noise > 0.0) {
        for (int ch = 0; ch < 3; ++ch) {
          color[c][ch] = cv::saturate_cast<std::uint8_t>(color[c][ch] + rng.gaussian(params.color_noise));
        }
      }
    }
  }
}

}  // namespace

struct RaycastCamera::Impl {
  std::vector<std::unique_ptr<SceneWorld>> worlds;  // kBullet: one per thread
  std::unique_ptr<EmbreeScene> embree;               // kEmbree
  std::vector<Primitive> primitives;                 // body index -> primitive
  std::vector<std::shared_ptr<const TriangleMesh>> meshes;  // kBullet: body P + i -> mesh i
  // kAnalytic: each primitive's world-to-local transform, and the tree of
  // their world bounding boxes (padded for the tree's single precision).
  std::vector<Eigen::Isometry3d> X_PW;
  btDbvt tree;
  int threads{1};
  long long frames{0};

  // A frame's view of primitive i in its own frame: the camera centre, and
  // the map from a camera ray (x, y, 1) to its segment to z = max_depth.
  struct LocalView {
    Eigen::Vector3d origin;
    Eigen::Matrix3d segment_of_ray;
  };

  // The nearest hit of the camera ray d_C (t ∈ [0, 1] of its segment) with
  // the candidate primitives.
  Hit CastAnalytic(const std::vector<int>& candidates, const std::vector<LocalView>& views,
                   const Eigen::Vector3d& d_C) const {
    Hit hit;
    Eigen::Vector3d n_P = Eigen::Vector3d::Zero(), nearest_n_P = Eigen::Vector3d::Zero();
    for (const int i : candidates) {
      const std::size_t k = static_cast<std::size_t>(i);
      const double t = IntersectPrimitiveLocal(primitives[k], views[k].origin, views[k].segment_of_ray * d_C, &n_P);
      if (t < hit.fraction || (t == hit.fraction && i < hit.primitive)) {
        hit.fraction = t;
        hit.primitive = i;
        nearest_n_P = n_P;
      }
    }
    if (hit.primitive >= 0) {
      hit.normal_W = X_PW[static_cast<std::size_t>(hit.primitive)].linear().transpose() * nearest_n_P;
      Label(&hit);
    }
    return hit;
  }

  // The colour and label of a hit of body hit->primitive: a primitive, or
  // (kBullet) mesh body − P at `triangle`'s barycentric (u, v).
  void Label(Hit* hit, int triangle = -1, float u = 0.0f, float v = 0.0f) const {
    hit->found = true;
    const auto body = static_cast<std::size_t>(hit->primitive);
    if (body < primitives.size()) {
      hit->color_rgb = primitives[body].color_rgb;
      hit->ooi = primitives[body].ooi;
      return;
    }
    const TriangleMesh& mesh = *meshes[body - primitives.size()];
    const auto t = static_cast<std::size_t>(triangle);
    const MeshMaterial& m = mesh.materials[mesh.material[t]];
    hit->color_rgb = m.ColorAt(mesh.UvAt(t, u, v));
    hit->ooi = m.ooi;
  }
};

RaycastCamera::RaycastCamera(const SceneGeometry& geometry, const RaycastCameraParams& params)
    : params_(params), impl_(std::make_unique<Impl>()) {
  params_.Validate();
  impl_->threads = params_.threads > 0 ? params_.threads
                                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::vector<Primitive>& primitives = geometry.primitives;
  impl_->primitives = primitives;
  impl_->meshes = geometry.meshes;
  CheckEngine(geometry, params_);
  if (params_.engine == RayEngine::kEmbree) {
    impl_->embree = std::make_unique<EmbreeScene>(geometry);
    return;
  }
  if (params_.engine == RayEngine::kBullet) {
    for (int t = 0; t < impl_->threads; ++t) {
      auto world = std::make_unique<SceneWorld>();
      world->SetExactRayCasts(true);
      for (const Primitive& p : primitives) world->AddPrimitive(p);  // bodies 0 .. P − 1
      for (const auto& mesh : geometry.meshes) world->AddMesh(mesh);  // bodies P ..
      impl_->worlds.push_back(std::move(world));
    }
    return;
  }
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    const Primitive& p = primitives[i];
    ValidatePrimitive(p);
    impl_->X_PW.push_back(p.X_WP.inverse());
    const Eigen::Vector3d half = p.X_WP.linear().cwiseAbs() * PrimitiveHalfExtents(p);
    const Eigen::Vector3d centre = p.X_WP.translation();
    const double pad = 1e-5 + 1e-6 * (centre.cwiseAbs().maxCoeff() + half.maxCoeff());
    const Eigen::Vector3d lo = centre - half - Eigen::Vector3d::Constant(pad);
    const Eigen::Vector3d hi = centre + half + Eigen::Vector3d::Constant(pad);
    impl_->tree.insert(btDbvtVolume::FromMM(ToBtVector(lo), ToBtVector(hi)),
                       reinterpret_cast<void*>(static_cast<std::intptr_t>(i)));
  }
}

RaycastCamera::~RaycastCamera() = default;

void RaycastCamera::CheckEngine(const SceneGeometry& geometry, const RaycastCameraParams& params) {
  UNVEIL_THROW_UNLESS(geometry.meshes.empty() || params.engine != RayEngine::kAnalytic,
                      "camera: engine analytic renders primitives only, and the scene has "
                          << geometry.meshes.size() << " meshes: use engine embree (or bullet, the reference)");
}

int RaycastCamera::threads() const { return impl_->threads; }

RenderedFrame RaycastCamera::Render(const Eigen::Isometry3d& X_WC) {
  const int s = params_.stride;
  RenderedFrame frame = BlankFrame(params_);
  const int cols = frame.bgr.cols, rows = frame.bgr.rows;

  const CameraIntrinsics& k = params_.intrinsics;
  const Eigen::Vector3d p_WC = X_WC.translation();
  const Eigen::Matrix3d& R_WC = X_WC.linear();
  const double z_max = params_.max_depth;
  auto to_bgr = [](const Eigen::Vector3d& rgb) {
    return cv::Vec3b(cv::saturate_cast<std::uint8_t>(255.0 * rgb.z()),
                     cv::saturate_cast<std::uint8_t>(255.0 * rgb.y()),
                     cv::saturate_cast<std::uint8_t>(255.0 * rgb.x()));
  };
  const cv::Vec3b background = to_bgr(params_.background_rgb);
  // The ray through strided pixel (c, r), camera frame, z = 1.
  auto ray_C = [&](double c, double r) { return Eigen::Vector3d((c * s - k.cx) / k.fx, (r * s - k.cy) / k.fy, 1.0); };
  auto shade = [&](int r, int c, const Eigen::Vector3d& d_W, const Hit& hit) {
    if (!hit.found) {
      frame.bgr.at<cv::Vec3b>(r, c) = background;
      return;
    }
    const double z = hit.fraction * z_max;  // depth along the optical axis
    const double cosine = std::abs(hit.normal_W.normalized().dot(d_W.normalized()));
    frame.bgr.at<cv::Vec3b>(r, c) = to_bgr(hit.color_rgb * (params_.ambient + (1.0 - params_.ambient) * cosine));
    frame.depth.at<float>(r, c) = z >= params_.min_depth ? static_cast<float>(z) : 0.0f;
    frame.ooi_mask.at<std::uint8_t>(r, c) = hit.ooi ? 255 : 0;
  };
  const int threads = impl_->threads;
  const int tiles_x = (cols + kTile - 1) / kTile, tiles_y = (rows + kTile - 1) / kTile;
  std::function<void(int)> render_part;
  std::vector<Impl::LocalView> views;  // kAnalytic
  if (params_.engine == RayEngine::kBullet) {
    render_part = [&](int t) {  // rows t, t + threads, ... on world t
      const SceneWorld& world = *impl_->worlds[static_cast<std::size_t>(t)];
      for (int r = t; r < rows; r += threads) {
        for (int c = 0; c < cols; ++c) {
          // The ray through the pixel, to the plane z_C = max_depth.
          const Eigen::Vector3d d_W = R_WC * ray_C(c, r);
          Hit hit;
          if (const auto h = world.CastRay(p_WC, p_WC + z_max * d_W)) {
            hit.fraction = h->fraction;
            hit.normal_W = h->normal_W;
            hit.primitive = h->body;
            impl_->Label(&hit, h->triangle, h->u, h->v);
          }
          shade(r, c, d_W, hit);
        }
      }
    };
  } else if (params_.engine == RayEngine::kEmbree) {
    render_part = [&](int t) {  // tiles t, t + threads, ...
      const EmbreeScene& scene = *impl_->embree;
      for (int tile = t; tile < tiles_x * tiles_y; tile += threads) {
        const int c0 = (tile % tiles_x) * kTile, r0 = (tile / tiles_x) * kTile;
        const int c1 = std::min(cols, c0 + kTile) - 1, r1 = std::min(rows, r0 + kTile) - 1;
        // 4x4 blocks of the tile, each one Embree packet. t of the ray
        // p_WC + t·d_W is the depth along the optical axis (d_C's z is 1).
        for (int br = r0; br <= r1; br += 4) {
          for (int bc = c0; bc <= c1; bc += 4) {
            Eigen::Vector3d d_W[16];
            int pixel_r[16], pixel_c[16], count = 0;
            for (int r = br; r <= std::min(r1, br + 3); ++r) {
              for (int c = bc; c <= std::min(c1, bc + 3); ++c) {
                d_W[count] = R_WC * ray_C(c, r);
                pixel_r[count] = r;
                pixel_c[count++] = c;
              }
            }
            std::optional<SurfaceHit> hits[16];
            scene.IntersectPacket(p_WC, d_W, count, z_max, hits);
            for (int i = 0; i < count; ++i) {
              Hit hit;
              if (const auto& h = hits[i]) {
                hit.found = true;
                hit.fraction = h->t / z_max;
                hit.normal_W = h->normal_W;
                hit.color_rgb = h->color_rgb;
                hit.ooi = h->ooi;
              }
              shade(pixel_r[i], pixel_c[i], d_W[i], hit);
            }
          }
        }
      }
    };
  } else {
    views.resize(impl_->primitives.size());
    for (std::size_t i = 0; i < views.size(); ++i) {
      views[i].origin = impl_->X_PW[i] * p_WC;
      views[i].segment_of_ray = impl_->X_PW[i].linear() * R_WC * z_max;
    }
    render_part = [&](int t) {  // tiles t, t + threads, ...
      std::vector<int> candidates;
      for (int tile = t; tile < tiles_x * tiles_y; tile += threads) {
        const int c0 = (tile % tiles_x) * kTile, r0 = (tile / tiles_x) * kTile;
        const int c1 = std::min(cols, c0 + kTile) - 1, r1 = std::min(rows, r0 + kTile) - 1;
        TileCandidates(impl_->tree, X_WC, z_max, ray_C(c0, r0), ray_C(c1, r1), &candidates);
        for (int r = r0; r <= r1; ++r) {
          for (int c = c0; c <= c1; ++c) {
            const Eigen::Vector3d d_C = ray_C(c, r);
            shade(r, c, R_WC * d_C, impl_->CastAnalytic(candidates, views, d_C));
          }
        }
      }
    };
  }
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(render_part, t);
  render_part(0);
  for (auto& thread : pool) thread.join();

  AddNoise(params_, impl_->frames++, &frame);
  return frame;
}

}  // namespace unveil
