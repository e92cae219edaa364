#include "lib/perception/rgbd_to_cloud.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "lib/common/check.h"

namespace unveil {

void CloudOptions::Validate() const {
  UNVEIL_THROW_UNLESS(std::isfinite(min_depth) && min_depth >= 0.0,
                      "min_depth must be >= 0, got " << min_depth);
  UNVEIL_THROW_UNLESS(std::isfinite(max_depth) && max_depth > min_depth,
                      "max_depth must be > min_depth (" << min_depth << "), got " << max_depth);
  UNVEIL_THROW_UNLESS(stride >= 1, "stride must be >= 1, got " << stride);
  UNVEIL_THROW_UNLESS(std::isfinite(voxel_leaf) && voxel_leaf >= 0.0,
                      "voxel_leaf must be >= 0, got " << voxel_leaf);
  cleaning.Validate();
}

void DepthCleaning::Validate() const {
  UNVEIL_THROW_UNLESS(std::isfinite(edge_ratio) && edge_ratio >= 0.0 && edge_ratio < 1.0,
                      "depth_edge_ratio must be in [0, 1), got " << edge_ratio);
  UNVEIL_THROW_UNLESS(speckle_max_area >= 0 && speckle_max_area <= 1000000,
                      "speckle_max_area must be in [0, 1e6] px, got " << speckle_max_area);
  UNVEIL_THROW_UNLESS(std::isfinite(speckle_max_step) && speckle_max_step > 0.0,
                      "speckle_max_step must be > 0 m, got " << speckle_max_step);
}

std::vector<YamlField> DepthCleaningFields(DepthCleaning* c) {
  return {{"depth_edge_ratio", &c->edge_ratio},
          {"speckle_max_area", &c->speckle_max_area},
          {"speckle_max_step", &c->speckle_max_step}};
}

ClassifiedPoints SplitByLabel(const LabelledCloud& cloud) {
  long n_ooi = 0;
  for (const auto& p : cloud.points) n_ooi += p.label == kLabelOoi ? 1 : 0;
  return SplitByLabel(cloud, n_ooi);
}

ClassifiedPoints SplitByLabel(const LabelledCloud& cloud, long n_ooi) {
  const auto size = static_cast<long>(cloud.size());
  if (n_ooi < 0 || n_ooi > size) {
    throw std::logic_error("SplitByLabel: " + std::to_string(n_ooi) + " OOI points of " + std::to_string(size));
  }
  ClassifiedPoints out;
  out.ooi_C.resize(3, n_ooi);
  out.obstacle_C.resize(3, size - n_ooi);
  double* ooi = out.ooi_C.data();
  double* obstacle = out.obstacle_C.data();
  double* const ooi_end = ooi + 3 * n_ooi;
  double* const obstacle_end = obstacle + 3 * (size - n_ooi);
  for (const auto& p : cloud.points) {
    const bool is_ooi = p.label == kLabelOoi;
    double*& to = is_ooi ? ooi : obstacle;
    if (to == (is_ooi ? ooi_end : obstacle_end)) {
      throw std::logic_error("SplitByLabel: the cloud holds " + std::string(is_ooi ? "more" : "fewer") + " than " +
                             std::to_string(n_ooi) + " OOI points");
    }
    to[0] = p.x;
    to[1] = p.y;
    to[2] = p.z;
    to += 3;
  }
  return out;
}

namespace {

void CheckFrame(const cv::Mat& bgr, const cv::Mat& depth, const cv::Mat& mask) {
  UNVEIL_THROW_UNLESS(!bgr.empty() && bgr.type() == CV_8UC3,
                      "the colour image must be 8-bit BGR, got OpenCV type " << bgr.type());
  UNVEIL_THROW_UNLESS(depth.type() == CV_16UC1 || depth.type() == CV_32FC1,
                      "the depth image must be 16-bit (units) or 32-bit float (m), got OpenCV type "
                          << depth.type());
  UNVEIL_THROW_UNLESS(depth.size() == bgr.size(),
                      "the depth image is " << depth.cols << "x" << depth.rows
                                            << " but the colour image is " << bgr.cols << "x"
                                            << bgr.rows);
  UNVEIL_THROW_UNLESS(mask.empty() || (mask.type() == CV_8UC1 && mask.size() == bgr.size()),
                      "the mask must be 8-bit and " << bgr.cols << "x" << bgr.rows);
}

// The pixels of the stride's grid, and the depth kept at each (0: dropped).
struct DepthGrid {
  int stride{1}, rows{0}, cols{0};
  std::vector<float> kept;
  float& at(int gv, int gu) {
    return kept[static_cast<std::size_t>(gv) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(gu)];
  }
};

// The depth of every grid pixel in range and, with the cleaning's range test
// (DepthCleaning::edge_ratio), off a depth edge. Depth of type T: uint16_t
// (units of depth_scale) or float (m).
template <typename T>
void KeepDepthsOf(const cv::Mat& depth, const CameraIntrinsics& k, const CloudOptions& options, DepthGrid* grid,
                  CloudStats* stats) {
  const int s = grid->stride;
  const float scale = std::is_same_v<T, float> ? 1.0f : static_cast<float>(k.depth_scale);
  const float z_min = static_cast<float>(options.min_depth);
  const float z_max = static_cast<float>(options.max_depth);
  const float edge_ratio = static_cast<float>(options.cleaning.edge_ratio);
  auto depth_at = [&](int v, int u) { return static_cast<float>(depth.ptr<T>(v)[u]) * scale; };
  // A pixel is at a depth edge when a 4-neighbour is nearer by more than
  // edge_ratio·z (the far side of an edge, and the flying pixels on it), or
  // when along one axis one neighbour is farther by more than that and the
  // other is not (the near side of an edge, and flying pixels pushed back
  // less than the ratio). A pixel with both neighbours of an axis farther is
  // a ridge, an object one pixel wide (a wire, a thin stalk), and stays.
  auto at_depth_edge = [&](int v, int u, float z) {
    const float jump = edge_ratio * z;
    for (int axis = 0; axis < 2; ++axis) {
      bool farther[2] = {false, false};
      for (int side = 0; side < 2; ++side) {
        const int step = side == 0 ? -s : s;
        const int vv = axis == 0 ? v + step : v, uu = axis == 0 ? u : u + step;
        if (vv < 0 || vv >= depth.rows || uu < 0 || uu >= depth.cols) continue;
        const float n = depth_at(vv, uu);
        if (!(n > 0.0f) || !std::isfinite(n)) continue;
        if (z - n > jump) return true;
        farther[side] = n - z > jump;
      }
      if (farther[0] != farther[1]) return true;
    }
    return false;
  };
  stats->pixels += grid->rows * grid->cols;
  for (int gv = 0; gv < grid->rows; ++gv) {
    const int v = gv * s;
    const T* row = depth.ptr<T>(v);
    float* kept = &grid->at(gv, 0);
    for (int gu = 0; gu < grid->cols; ++gu) {
      const int u = gu * s;
      const float z = static_cast<float>(row[u]) * scale;
      if (!(z > 0.0f) || !std::isfinite(z)) {  // 0, negative, NaN or inf
        ++stats->invalid_depth;
      } else if (z < z_min || z > z_max) {
        ++stats->out_of_range;
      } else if (edge_ratio > 0.0f && at_depth_edge(v, u, z)) {
        ++stats->depth_edge;
      } else {
        kept[gu] = z;
      }
    }
  }
}

DepthGrid KeepDepths(const cv::Mat& depth, const CameraIntrinsics& k, const CloudOptions& options, CloudStats* stats) {
  DepthGrid grid;
  const int s = grid.stride = options.stride;
  grid.rows = (depth.rows + s - 1) / s;
  grid.cols = (depth.cols + s - 1) / s;
  grid.kept.assign(static_cast<std::size_t>(grid.rows) * static_cast<std::size_t>(grid.cols), 0.0f);
  if (depth.type() == CV_16UC1) {
    KeepDepthsOf<std::uint16_t>(depth, k, options, &grid, stats);
  } else {
    KeepDepthsOf<float>(depth, k, options, &grid, stats);
  }
  return grid;
}

// The speckle filter (DepthCleaning::speckle_max_area): regions grown over
// 4-neighbours of close depth, the small ones dropped.
void DropSpeckles(const DepthCleaning& cleaning, DepthGrid* grid, CloudStats* stats) {
  const float step = static_cast<float>(cleaning.speckle_max_step);
  std::vector<float>& kept = grid->kept;
  std::vector<int> region(kept.size(), -1), members, stack;
  for (std::size_t seed = 0; seed < kept.size(); ++seed) {
    if (kept[seed] == 0.0f || region[seed] >= 0) continue;
    members.clear();
    stack.assign(1, static_cast<int>(seed));
    region[seed] = static_cast<int>(seed);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      members.push_back(i);
      const int gv = i / grid->cols, gu = i % grid->cols;
      const int nv[4] = {gv - 1, gv + 1, gv, gv}, nu[4] = {gu, gu, gu - 1, gu + 1};
      for (int n = 0; n < 4; ++n) {
        if (nv[n] < 0 || nv[n] >= grid->rows || nu[n] < 0 || nu[n] >= grid->cols) continue;
        const int j = nv[n] * grid->cols + nu[n];
        if (kept[static_cast<std::size_t>(j)] == 0.0f || region[static_cast<std::size_t>(j)] >= 0) continue;
        if (std::abs(kept[static_cast<std::size_t>(j)] - kept[static_cast<std::size_t>(i)]) > step) continue;
        region[static_cast<std::size_t>(j)] = static_cast<int>(seed);
        stack.push_back(j);
      }
    }
    if (static_cast<int>(members.size()) < cleaning.speckle_max_area) {
      for (int i : members) kept[static_cast<std::size_t>(i)] = 0.0f;
      stats->speckle += static_cast<int>(members.size());
    }
  }
}

// Every kept pixel back-projected (`kept` of them, as the stats count them),
// with its colour and label; `n_ooi` counts those labelled OOI.
LabelledCloudPtr BackProject(const DepthGrid& grid, std::size_t kept, const cv::Mat& bgr, const cv::Mat& mask,
                             const CameraIntrinsics& k, int* n_ooi) {
  const float inv_fx = static_cast<float>(1.0 / k.fx), inv_fy = static_cast<float>(1.0 / k.fy);
  const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
  auto cloud = std::make_shared<LabelledCloud>();
  // Reserved for the kept pixels and filled in place: each point is written
  // while its cache line is hot (a resize first would write the 32-byte
  // points of the whole frame twice).
  cloud->points.reserve(kept);
  int ooi = 0;
  for (int gv = 0; gv < grid.rows; ++gv) {
    const int v = gv * grid.stride;
    const cv::Vec3b* color = bgr.ptr<cv::Vec3b>(v);
    const std::uint8_t* m = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(v);
    const float y_factor = (static_cast<float>(v) - cy) * inv_fy;
    const float* z_row = grid.kept.data() + static_cast<std::size_t>(gv) * static_cast<std::size_t>(grid.cols);
    for (int gu = 0; gu < grid.cols; ++gu) {
      const float z = z_row[gu];
      if (z == 0.0f) continue;
      const int u = gu * grid.stride;
      pcl::PointXYZRGBL& p = cloud->points.emplace_back();
      p.x = (static_cast<float>(u) - cx) * inv_fx * z;
      p.y = y_factor * z;
      p.z = z;
      p.b = color[u][0];
      p.g = color[u][1];
      p.r = color[u][2];
      p.a = 255;
      const bool is_ooi = m != nullptr && m[u] != 0;
      p.label = is_ooi ? kLabelOoi : kLabelOther;
      ooi += is_ooi ? 1 : 0;
    }
  }
  *n_ooi = ooi;
  cloud->width = static_cast<std::uint32_t>(cloud->points.size());
  cloud->height = 1;
  cloud->is_dense = true;
  return cloud;
}

// PCL's voxel grid at `leaf` (m). PCL indexes voxels with 32-bit integers;
// past that it warns (silenced) and returns the cloud unfiltered: refused.
LabelledCloudPtr VoxelFilter(const LabelledCloudPtr& cloud, double leaf) {
  Eigen::Array3d lo = Eigen::Array3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& p : cloud->points) {
    lo = lo.min(Eigen::Array3d(p.x, p.y, p.z));
    hi = hi.max(Eigen::Array3d(p.x, p.y, p.z));
  }
  const Eigen::Array3d cells = (hi - lo) / leaf + 1.0;
  UNVEIL_THROW_UNLESS(cells.prod() < 2147483647.0,
                      "voxel_leaf " << leaf << " m is too small for the cloud's extent (" << (hi - lo).transpose()
                                    << " m)");
  pcl::VoxelGrid<pcl::PointXYZRGBL> grid;
  const float f = static_cast<float>(leaf);
  grid.setLeafSize(f, f, f);
  grid.setInputCloud(cloud);
  auto filtered = std::make_shared<LabelledCloud>();
  grid.filter(*filtered);
  return filtered;
}

}  // namespace

LabelledCloudPtr RgbdToCloud(const cv::Mat& bgr, const cv::Mat& depth, const cv::Mat& mask,
                             const CameraIntrinsics& k, const CloudOptions& options,
                             CloudStats* stats_out) {
  options.Validate();
  k.Validate();
  CheckFrame(bgr, depth, mask);
  CloudStats stats;
  DepthGrid grid = KeepDepths(depth, k, options, &stats);
  if (options.cleaning.speckle_max_area > 0) DropSpeckles(options.cleaning, &grid, &stats);
  const int kept = stats.pixels - stats.invalid_depth - stats.out_of_range - stats.depth_edge - stats.speckle;
  LabelledCloudPtr cloud = BackProject(grid, static_cast<std::size_t>(kept), bgr, mask, k, &stats.ooi_points);
  if (options.voxel_leaf > 0.0 && !cloud->empty()) {
    cloud = VoxelFilter(cloud, options.voxel_leaf);
    stats.ooi_points = 0;
    for (const auto& p : cloud->points) stats.ooi_points += p.label == kLabelOoi ? 1 : 0;
  }
  stats.points = static_cast<int>(cloud->size());
  if (stats_out != nullptr) *stats_out = stats;
  return cloud;
}

}  // namespace unveil
