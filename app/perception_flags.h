#pragma once
/// @file
/// The flags of the RGB-D perception (segmentation, depth cleaning, cloud)
/// that every program taking camera frames has: unveil-replay on recorded
/// frames, unveil-camera-node on a live camera's. The defaults printed are
/// the caller's, from the struct that owns them.

#include <cmath>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "lib/common/check.h"
#include "lib/common/field_table.h"
#include "lib/perception/rgbd_to_cloud.h"
#include "lib/perception/segmentation.h"

namespace unveil {

struct PerceptionFlags {
  std::optional<std::string> segmentation;
  std::optional<int> stride;
  std::optional<double> voxel, depth_edge, min_depth, max_depth;
};

inline void AddPerceptionFlags(CLI::App& app, PerceptionFlags* flags, const CloudOptions& defaults,
                               const std::string& stride_note = "") {
  auto number = [](double value) { return FormatNumber(value, 0); };
  app.add_option("--segmentation", flags->segmentation,
                 "the perception file: segmentation and depth cleaning (YAML, as unveil-fit-segmentation writes "
                 "it; default data/params/red_segmentation.yaml's thresholds)");
  app.add_option("--stride", flags->stride,
                 "RGB-D frames: keep every N-th pixel (default " + number(defaults.stride) + stride_note + ")");
  app.add_option("--voxel", flags->voxel, "RGB-D frames: voxel-grid leaf (m; 0 = none)");
  app.add_option("--depth-edge", flags->depth_edge,
                 "RGB-D frames: drop the pixels at depth edges, where a 4-neighbour differs by more than this "
                 "fraction of the depth (a real camera's flying pixels; 0 = off, the default)");
  app.add_option("--min-depth", flags->min_depth,
                 "RGB-D frames: nearest depth kept (m, " + number(defaults.min_depth) + ")");
  app.add_option("--max-depth", flags->max_depth,
                 "RGB-D frames: farthest depth kept (m, " + number(defaults.max_depth) + ")");
}

/// The flags given, over `segmentation` and `cloud`; InputError naming the
/// flag for a value out of range.
inline void ApplyPerceptionFlags(const PerceptionFlags& flags, SegmentationParams* segmentation, CloudOptions* cloud) {
  if (flags.segmentation) *segmentation = LoadSegmentationParams(*flags.segmentation, *segmentation, &cloud->cleaning);
  if (flags.stride) cloud->stride = *flags.stride;
  if (flags.voxel) cloud->voxel_leaf = *flags.voxel;
  if (flags.depth_edge) cloud->cleaning.edge_ratio = *flags.depth_edge;
  if (flags.min_depth) cloud->min_depth = *flags.min_depth;
  if (flags.max_depth) cloud->max_depth = *flags.max_depth;
  // Name the flag rather than the field where they differ.
  UNVEIL_THROW_UNLESS(cloud->stride >= 1, "--stride must be >= 1, got " << cloud->stride);
  UNVEIL_THROW_UNLESS(cloud->voxel_leaf >= 0.0, "--voxel must be >= 0 m, got " << cloud->voxel_leaf);
  UNVEIL_THROW_UNLESS(std::isfinite(cloud->cleaning.edge_ratio) && cloud->cleaning.edge_ratio >= 0.0 &&
                          cloud->cleaning.edge_ratio < 1.0,
                      "--depth-edge must be in [0, 1), got " << cloud->cleaning.edge_ratio);
  cloud->Validate();
}

}  // namespace unveil
