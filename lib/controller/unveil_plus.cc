#include "lib/controller/unveil_plus.h"

#include <cmath>
#include <limits>
#include <memory>

#include "lib/common/check.h"
#include "lib/controller/registry.h"

namespace unveil {

std::int64_t OoiMemory::Key(const Eigen::Vector3d& p) const {
  // 21 bits per axis: ±2^20 voxels (±5 km at 5 mm), clamped beyond.
  std::int64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor(p[a] / voxel_);
    const double c = std::max(-1048575.0, std::min(1048575.0, f));
    key = key << 21 | ((static_cast<std::int64_t>(c) + 1048576) & 0x1FFFFF);
  }
  return key;
}

Points3 OoiMemory::Hidden(const Eigen::Isometry3d& X_WC, const Points3& p_ooi_C) const {
  // The visible points by voxel, in the world frame.
  std::unordered_map<std::int64_t, std::vector<Eigen::Vector3d>> seen;
  for (Eigen::Index i = 0; i < p_ooi_C.cols(); ++i) {
    if (!p_ooi_C.col(i).allFinite()) continue;
    const Eigen::Vector3d p_W = X_WC * Eigen::Vector3d(p_ooi_C.col(i));
    seen[Key(p_W)].push_back(p_W);
  }
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  std::vector<Eigen::Vector3d> hidden;
  for (const auto& [key, voxel] : points_) {
    if (voxel.sightings < sightings_) continue;
    const Eigen::Vector3d& p_W = voxel.p_W;
    bool visible = false;
    for (int dx = -1; dx <= 1 && !visible; ++dx) {
      for (int dy = -1; dy <= 1 && !visible; ++dy) {
        for (int dz = -1; dz <= 1 && !visible; ++dz) {
          const auto found = seen.find(Key(p_W + voxel_ * Eigen::Vector3d(dx, dy, dz)));
          if (found == seen.end()) continue;
          for (const Eigen::Vector3d& q : found->second) visible = visible || (q - p_W).norm() <= voxel_;
        }
      }
    }
    const Eigen::Vector3d p_C = X_CW * p_W;
    if (!visible && p_C.z() > 0.0) hidden.push_back(p_C);
  }
  Points3 out(3, static_cast<Eigen::Index>(hidden.size()));
  for (std::size_t k = 0; k < hidden.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = hidden[k];
  return out;
}

void OoiMemory::Add(const Eigen::Isometry3d& X_WC, const Points3& p_ooi_C) {
  ++clouds_;
  for (Eigen::Index i = 0; i < p_ooi_C.cols(); ++i) {
    if (!p_ooi_C.col(i).allFinite()) continue;
    const Eigen::Vector3d p_W = X_WC * Eigen::Vector3d(p_ooi_C.col(i));
    const std::int64_t key = Key(p_W);
    auto found = points_.find(key);
    if (found == points_.end()) {
      if (static_cast<int>(points_.size()) >= max_points_) continue;
      found = points_.emplace(key, Voxel{p_W, 0, 0}).first;
    }
    Voxel& voxel = found->second;
    voxel.p_W = p_W;
    if (voxel.last_cloud == clouds_) continue;  // once per cloud
    voxel.last_cloud = clouds_;
    if (++voxel.sightings == sightings_) ++remembered_;
  }
}

Points3 TrimRays(const Points3& pivots_C, double trim) {
  Points3 trimmed = pivots_C;
  for (Eigen::Index i = 0; i < trimmed.cols(); ++i) {
    const double r = trimmed.col(i).norm();
    if (std::isfinite(r) && r > 2.0 * trim) trimmed.col(i) *= 1.0 - trim / r;
  }
  return trimmed;
}

double RollAngle(const Eigen::Matrix3d& R_WC, const Eigen::Vector3d& down_W) {
  const Eigen::Vector3d d = R_WC.transpose() * down_W;
  if (std::hypot(d.x(), d.y()) < std::sin(10.0 * M_PI / 180.0) * d.norm()) return 0.0;
  return std::atan2(d.x(), d.y());
}

Twist RollHoldTwist(const Eigen::Matrix3d& R_WC, const Eigen::Vector3d& down_W, double k, double tolerance,
                    double* roll) {
  Twist twist = Twist::Zero();
  *roll = RollAngle(R_WC, down_W);
  if (*roll == 0.0) return twist;
  const double excess = std::max(0.0, std::abs(*roll) - tolerance);
  twist[5] = -k * std::copysign(excess, *roll);
  return twist;
}

Twist ScanTwist(const Eigen::Vector3d& p_r_C, double t, double speed, double period) {
  Twist twist = Twist::Zero();
  if (!(p_r_C.squaredNorm() > 0.0)) return twist;
  const double phi = 2.0 * M_PI * t / period;
  const double growth = std::min(2.0, 1.0 + t / period);
  const Eigen::Vector3d omega = speed * growth * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0);
  twist.head<3>() = p_r_C.cross(omega);  // S(p_r) ω: p_r stays put in the camera frame
  twist.tail<3>() = omega;
  return twist;
}

Eigen::Vector3d NearestObstaclePoint(const Points3& p_obstacle_C) {
  double nearest = std::numeric_limits<double>::infinity();
  Eigen::Index at = -1;
  for (Eigen::Index j = 0; j < p_obstacle_C.cols(); ++j) {
    const double r = p_obstacle_C.col(j).norm();
    if (std::isfinite(r) && r > 0.0 && r < nearest) {
      nearest = r;
      at = j;
    }
  }
  return at < 0 ? Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity())
                : Eigen::Vector3d(p_obstacle_C.col(at));
}

Twist MarginTwist(const Eigen::Vector3d& nearest_C, double distance, double k) {
  Twist twist = Twist::Zero();
  const double r = nearest_C.norm();
  if (!(r < distance)) return twist;
  twist.head<3>() = -k * (1.0 - r / distance) * (nearest_C / r);
  return twist;
}

std::vector<YamlField> UnveilPlusParams::Fields() {
  return {
      {"plus_memory", &memory},         {"plus_memory_voxel", &memory_voxel},
      {"plus_memory_sightings", &memory_sightings},
      {"plus_search", &search},         {"plus_search_speed", &search_speed},
      {"plus_search_period", &search_period},
      {"plus_roll", &roll},             {"plus_k_roll", &k_roll},
      {"plus_roll_tolerance", &roll_tolerance},
      {"plus_margin", &margin},         {"plus_margin_distance", &margin_distance},
      {"plus_k_margin", &k_margin},
      {"plus_trim", &trim},             {"plus_trim_distance", &trim_distance},
  };
}

void UnveilPlusParams::Validate() const {
  auto positive = [](const char* name, double value) {
    UNVEIL_THROW_UNLESS(std::isfinite(value) && value > 0.0, name << " must be a finite number > 0, got " << value);
  };
  positive("plus_memory_voxel", memory_voxel);
  positive("plus_search_speed", search_speed);
  positive("plus_search_period", search_period);
  positive("plus_k_roll", k_roll);
  UNVEIL_THROW_UNLESS(roll_tolerance >= 0.0 && roll_tolerance < M_PI,
                      "plus_roll_tolerance must be in [0, pi) rad, got " << roll_tolerance);
  positive("plus_margin_distance", margin_distance);
  positive("plus_k_margin", k_margin);
  positive("plus_trim_distance", trim_distance);
  UNVEIL_THROW_UNLESS(memory_sightings >= 1 && memory_sightings <= 1000,
                      "plus_memory_sightings must be in [1, 1000], got " << memory_sightings);
}

namespace {

constexpr int kMemoryPoints = 4096;  // unveil+ remembers at most this many OOI voxels

class UnveilPlus final : public Controller {
 public:
  explicit UnveilPlus(const UnveilPlusParams& params)
      : params_(params), memory_(params.memory_voxel, kMemoryPoints, params.memory_sightings) {}

  void Reset() override {
    memory_.Clear();
    down_W_.reset();
    seen_ = searching_ = false;
    search_time_ = roll_ = 0.0;
    hidden_pivots_ = 0;
  }

  void OnPose(const Eigen::Isometry3d& X_WC) override {
    if (!down_W_) down_W_ = X_WC.linear().col(1);  // (c) the roll's reference: the first pose
  }

  CloudTerm OnCloud(const CloudView& cloud) override {
    // (a) The remembered points this cloud does not show act as pivots too.
    const Points3 hidden = params_.memory ? memory_.Hidden(cloud.X_WC, cloud.ooi_C) : Points3(3, 0);
    if (params_.memory) memory_.Add(cloud.X_WC, cloud.ooi_C);
    hidden_pivots_ = static_cast<int>(hidden.cols());
    seen_ = cloud.visible > 0 || memory_.size() > 0;  // (b) the scan runs while not
    searching_ = false;
    CloudTerm out;
    if (hidden.cols() == 0 && !params_.trim) {
      out.field = cloud.occlusion_field(cloud.ooi_C, cloud.obstacle_C);  // the paper's
    } else {
      Points3 pivots(3, cloud.ooi_C.cols() + hidden.cols());
      pivots << cloud.ooi_C, hidden;
      out.field = cloud.occlusion_field(params_.trim ? TrimRays(pivots, params_.trim_distance) : pivots,
                                        cloud.obstacle_C);
      out.field.n -= static_cast<int>(hidden.cols());
    }
    out.term = out.field.v_c2;
    // (d) The margin from the nearest obstacle point.
    if (params_.margin) out.term += MarginTwist(cloud.nearest_C, params_.margin_distance, params_.k_margin);
    return out;
  }

  Twist PerCycle(const CycleView& cycle) override {
    searching_ = params_.search && !seen_;
    if (!searching_) return Twist::Zero();
    const Twist scan = ScanTwist(cycle.p_r_C, search_time_, params_.search_speed, params_.search_period);  // (b)
    search_time_ += cycle.control_period;
    return scan;
  }

  // (c) The roll hold: the roll is the hold's alone. The other terms' ω_z is
  // removed (a rotation about the optical axis through the camera centre
  // moves no ray from it, so the unveiling loses nothing), and the hold is
  // added after the saturation of the parts and after the filter, so that
  // neither a barrier spike's scaling nor the filter's lag can take it
  // away: it acts on the roll measured this cycle.
  std::optional<OutputTerm> AfterFilter(const CycleView& cycle) override {
    if (!params_.roll || !cycle.X_WC || !down_W_) return std::nullopt;
    OutputTerm out;
    out.twist = RollHoldTwist(cycle.X_WC->linear(), *down_W_, params_.k_roll, params_.roll_tolerance, &roll_);
    out.owns[5] = true;
    return out;
  }

  std::vector<DiagnosticValue> Diagnostics() const override {
    return {{"remembered", static_cast<double>(memory_.size())},  // OOI voxels remembered (a)
            {"hidden_pivots", static_cast<double>(hidden_pivots_)},  // of them, hidden in the last cloud: pivots
            {"searching", searching_ ? 1.0 : 0.0},                  // the scan (b) is on
            {"roll", roll_, "rad"}};                                       // rad from the reference (c)
  }

 private:
  UnveilPlusParams params_;
  OoiMemory memory_;
  std::optional<Eigen::Vector3d> down_W_;  // the camera's y axis at the reference
  bool seen_{false};       // an OOI point was in the last cloud, or is remembered
  bool searching_{false};
  double search_time_{0.0};  // s of scan so far
  double roll_{0.0};
  int hidden_pivots_{0};
};

}  // namespace

ControllerEntry UnveilPlusEntry() {
  ControllerEntry e;
  e.name = "unveil+";
  e.help = "the paper's extended: memory, search, roll hold, margin, trimmed rays";
  e.defaults = ControllerParams::Of(UnveilPlusParams());
  e.parts = {{"memory", "plus_memory"}, {"search", "plus_search"}, {"roll", "plus_roll"},
             {"margin", "plus_margin"}, {"trim", "plus_trim"}};
  e.make = [](const ControllerParams& own) { return std::make_unique<UnveilPlus>(own.As<UnveilPlusParams>()); };
  return e;
}

}  // namespace unveil
