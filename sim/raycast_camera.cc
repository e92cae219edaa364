#include "sim/raycast_camera.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include <opencv2/core.hpp>

#include "lib/common/check.h"
#include "sim/scene_world.h"

namespace unveil {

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

struct RaycastCamera::Impl {
  std::vector<std::unique_ptr<SceneWorld>> worlds;  // one per thread
  std::vector<Primitive> primitives;                 // body index -> primitive
  long long frames{0};
};

RaycastCamera::RaycastCamera(const std::vector<Primitive>& primitives,
                             const RaycastCameraParams& params)
    : params_(params), impl_(std::make_unique<Impl>()) {
  params_.Validate();
  const int threads = params_.threads > 0
                          ? params_.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  impl_->primitives = primitives;
  for (int t = 0; t < threads; ++t) {
    auto world = std::make_unique<SceneWorld>();
    world->SetExactRayCasts(true);
    for (const Primitive& p : primitives) world->AddPrimitive(p);
    impl_->worlds.push_back(std::move(world));
  }
}

RaycastCamera::~RaycastCamera() = default;

int RaycastCamera::threads() const { return static_cast<int>(impl_->worlds.size()); }

RenderedFrame RaycastCamera::Render(const Eigen::Isometry3d& X_WC) {
  const int s = params_.stride;
  const int cols = (params_.width + s - 1) / s, rows = (params_.height + s - 1) / s;
  RenderedFrame frame;
  frame.bgr = cv::Mat(rows, cols, CV_8UC3);
  frame.depth = cv::Mat(rows, cols, CV_32FC1, cv::Scalar(0));
  frame.ooi_mask = cv::Mat(rows, cols, CV_8UC1, cv::Scalar(0));
  // Pixel (u', v') of the strided image is pixel (s·u', s·v') of the full one.
  frame.intrinsics = params_.intrinsics;
  frame.intrinsics.fx /= s;
  frame.intrinsics.fy /= s;
  frame.intrinsics.cx /= s;
  frame.intrinsics.cy /= s;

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
  auto render_rows = [&](int first, int step, const SceneWorld& world) {
    for (int r = first; r < rows; r += step) {
      cv::Vec3b* color = frame.bgr.ptr<cv::Vec3b>(r);
      float* depth = frame.depth.ptr<float>(r);
      std::uint8_t* mask = frame.ooi_mask.ptr<std::uint8_t>(r);
      for (int c = 0; c < cols; ++c) {
        // The ray through the pixel, to the plane z_C = max_depth.
        const Eigen::Vector3d d_C((c * s - k.cx) / k.fx, (r * s - k.cy) / k.fy, 1.0);
        const Eigen::Vector3d d_W = R_WC * d_C;
        const auto hit = world.CastRay(p_WC, p_WC + z_max * d_W);
        if (!hit) {
          color[c] = background;
          continue;
        }
        const double z = hit->fraction * z_max;  // depth along the optical axis
        const Primitive& primitive = impl_->primitives[static_cast<std::size_t>(hit->body)];
        const double cosine = std::abs(hit->normal_W.normalized().dot(d_W.normalized()));
        color[c] = to_bgr(primitive.color_rgb * (params_.ambient + (1.0 - params_.ambient) * cosine));
        depth[c] = z >= params_.min_depth ? static_cast<float>(z) : 0.0f;
        mask[c] = primitive.ooi ? 255 : 0;
      }
    }
  };
  const int threads = static_cast<int>(impl_->worlds.size());
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(render_rows, t, threads, std::cref(*impl_->worlds[t]));
  render_rows(0, threads, *impl_->worlds[0]);
  for (auto& thread : pool) thread.join();

  // Seeded noise, after the threads, so that a run is repeatable.
  const long long frame_number = impl_->frames++;
  if (params_.depth_noise > 0.0 || params_.color_noise > 0.0) {
    cv::RNG rng(static_cast<std::uint64_t>(params_.seed) * 1000003ULL + static_cast<std::uint64_t>(frame_number));
    for (int r = 0; r < rows; ++r) {
      float* depth = frame.depth.ptr<float>(r);
      cv::Vec3b* color = frame.bgr.ptr<cv::Vec3b>(r);
      for (int c = 0; c < cols; ++c) {
        if (params_.depth_noise > 0.0 && depth[c] > 0.0f) {
          const double z = depth[c];
          const double noisy = z + rng.gaussian(params_.depth_noise * z * z);
          // Noise does not carry a return out of the depth range: 0 there, as a RealSense.
          depth[c] = noisy >= params_.min_depth && noisy <= params_.max_depth ? static_cast<float>(noisy) : 0.0f;
        }
        if (params_.color_noise > 0.0) {
          for (int ch = 0; ch < 3; ++ch) {
            color[c][ch] = cv::saturate_cast<std::uint8_t>(color[c][ch] + rng.gaussian(params_.color_noise));
          }
        }
      }
    }
  }
  return frame;
}

}  // namespace unveil
