#include "lib/controller/nbv.h"

#include <cmath>
#include <limits>
#include <memory>
#include <algorithm>
#include <optional>
#include <vector>

#include "lib/common/check.h"
#include "lib/controller/map_view_scorer.h"
#include "lib/controller/registry.h"
#include "lib/controller/view_scorer.h"
#include "lib/safety/voxel_map.h"

namespace unveil {

std::vector<YamlField> NbvParams::Fields() {
  return {{"nbv_candidates", &candidates},
          {"nbv_cone", &cone},
          {"nbv_speed", &speed},
          {"nbv_gain", &gain},
          {"nbv_reached", &reached},
          {"nbv_min_improvement", &min_improvement},
          {"nbv_map_radius", &map_radius},
          {"nbv_map_ooi_radius", &map_ooi_radius},
          {"nbv_map_ooi_weight", &map_ooi_weight},
          {"nbv_map_min_improvement", &map_min_improvement},
          {"nbv_map_rays", &map_rays},
          {"nbv_map_beyond_box", &map_beyond_box},
          {"nbv_oracle", &oracle}};
}

void NbvParams::Validate() const {
  auto positive = [](const char* name, double value) {
    UNVEIL_THROW_UNLESS(std::isfinite(value) && value > 0.0, name << " must be a finite number > 0, got " << value);
  };
  UNVEIL_THROW_UNLESS(candidates >= 1 && candidates <= 1000, "nbv_candidates must be in [1, 1000], got " << candidates);
  UNVEIL_THROW_UNLESS(cone > 0.0 && cone < M_PI, "nbv_cone must be in (0, pi) rad, got " << cone);
  positive("nbv_speed", speed);
  positive("nbv_gain", gain);
  positive("nbv_reached", reached);
  UNVEIL_THROW_UNLESS(std::isfinite(min_improvement) && min_improvement >= 0.0,
                      "nbv_min_improvement must be >= 0, got " << min_improvement);
  positive("nbv_map_radius", map_radius);
  positive("nbv_map_ooi_radius", map_ooi_radius);
  UNVEIL_THROW_UNLESS(std::isfinite(map_ooi_weight) && map_ooi_weight >= 0.0,
                      "nbv_map_ooi_weight must be >= 0, got " << map_ooi_weight);
  UNVEIL_THROW_UNLESS(std::isfinite(map_min_improvement) && map_min_improvement >= 0.0,
                      "nbv_map_min_improvement must be >= 0, got " << map_min_improvement);
  UNVEIL_THROW_UNLESS(map_rays >= 1 && map_rays <= 1000, "nbv_map_rays must be in [1, 1000], got " << map_rays);
}

std::vector<Eigen::Isometry3d> NbvCandidates(const Eigen::Isometry3d& X_WC, const Eigen::Vector3d& center_W,
                                             int count, double cone) {
  std::vector<Eigen::Isometry3d> poses;
  const Eigen::Vector3d offset = X_WC.translation() - center_W;
  const double radius = offset.norm();
  if (!(radius > 0.0) || count < 1) return poses;
  // The cap's frame: its axis the camera's direction from the centre.
  const Eigen::Quaterniond to_axis = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), offset / radius);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  const Eigen::Vector3d y_camera = X_WC.linear().col(1);
  for (int k = 0; k < count; ++k) {
    const double cos_theta = 1.0 - (1.0 - std::cos(cone)) * (k + 0.5) / count;
    const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
    const double phi = golden * k;
    const Eigen::Vector3d direction =
        to_axis * Eigen::Vector3d(sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = center_W + radius * direction;
    const Eigen::Vector3d z = -direction;  // looking at the centre
    Eigen::Vector3d y = y_camera - y_camera.dot(z) * z;
    if (y.norm() < 1e-9) y = z.unitOrthogonal();  // (the camera's y along the view: any roll)
    y.normalize();
    pose.linear().col(0) = y.cross(z);
    pose.linear().col(1) = y;
    pose.linear().col(2) = z;
    poses.push_back(pose);
  }
  return poses;
}

namespace {

class Nbv final : public Controller {
 public:
  explicit Nbv(const NbvParams& params) : params_(params) {
    if (!params_.oracle) {
      VoxelMapParams map;
      map.rays_beyond_box = params_.map_beyond_box;
      map_ = std::make_unique<VoxelMap>(map);
    }
  }

  void Reset() override {
    goal_W_.reset();
    converged_ = moving_ = false;
    last_error_ = 0.0;
    stall_clouds_ = 0;
    if (map_ && map_->observed() > 0) map_->Clear();
    frustum_ = MapViewParams();
    frustum_seen_ = false;
  }

  CloudTerm OnCloud(const CloudView& cloud) override {
    moving_ = false;
    const Eigen::Isometry3d& X_WC = cloud.X_WC;
    std::unique_ptr<MapViewScorer> on_map;
    const ViewScorer* scorer = cloud.scorer;
    if (params_.oracle) {
      UNVEIL_THROW_UNLESS(scorer != nullptr, "nbv-oracle needs views to score (a simulated scene)");
    } else {
      Map(cloud);
      MapViewParams view = frustum_;
      view.rays = params_.map_rays;
      view.ooi_weight = params_.map_ooi_weight;
      if (cloud.roi_center_W) {  // (a ROI off the map: every view scores 0)
        if (map_->Inside(*cloud.roi_center_W)) {
          Region(*cloud.roi_center_W, &view);
        } else {
          view.center_W = *cloud.roi_center_W;
        }
      }
      on_map = std::make_unique<MapViewScorer>(*map_, view);
      scorer = on_map.get();
    }
    bool reached = false, stalled = false;
    if (goal_W_) {
      // Stalled: the goal got no nearer by 5 % (or 2 mm) from one cloud to
      // the next, kStallClouds times running (v_c1 holding the camera at
      // the ROI's radius against the move, or the arm at a limit).
      const double error = (*goal_W_ - X_WC.translation()).norm();
      reached = error <= params_.reached;
      stall_clouds_ = last_error_ - error < std::min(0.05 * last_error_, 0.002) ? stall_clouds_ + 1 : 0;
      stalled = stall_clouds_ >= kStallClouds;
      last_error_ = error;
    }
    if (cloud.roi_center_W && !converged_ && (!goal_W_ || reached || stalled)) {  // a decision
      const double current = scorer->Score(X_WC);
      double best = -std::numeric_limits<double>::infinity();
      Eigen::Vector3d best_W = X_WC.translation();
      for (const Eigen::Isometry3d& pose : NbvCandidates(X_WC, *cloud.roi_center_W, params_.candidates, params_.cone)) {
        const double score = scorer->Score(pose);
        if (score > best) {
          best = score;
          best_W = pose.translation();
        }
      }
      if (best > current + (params_.oracle ? params_.min_improvement : params_.map_min_improvement)) {
        goal_W_ = best_W;
        last_error_ = (best_W - X_WC.translation()).norm();
        stall_clouds_ = 0;
      } else {
        goal_W_.reset();
        converged_ = true;
      }
    }
    CloudTerm out;
    out.field = CountPoints(cloud.ooi_C, cloud.obstacle_C, cloud.visible);
    return out;
  }

  Twist PerCycle(const CycleView& cycle) override {  // to the goal
    Twist v = Twist::Zero();
    if (!goal_W_ || !cycle.X_WC) return v;
    const Eigen::Vector3d error_W = *goal_W_ - cycle.X_WC->translation();
    const double distance = error_W.norm();
    moving_ = distance > 0.0;
    if (distance > 0.0) {
      const double speed = std::min(params_.speed, params_.gain * distance);
      v.head<3>() = cycle.X_WC->linear().transpose() * (speed / distance * error_W);
    }
    return v;
  }

  std::vector<DiagnosticValue> Diagnostics() const override {
    return {{"moving_to_goal", moving_ ? 1.0 : 0.0}, {"converged", converged_ ? 1.0 : 0.0}};
  }

 private:
  // Inserts the cloud into the map, and widens the
  // frustum to its points.
  void Map(const CloudView& cloud) {
    map_->InsertWorld(cloud.X_WC.translation(), cloud.X_WC * cloud.ooi_C, cloud.X_WC * cloud.obstacle_C);
    for (const Points3* points : {&cloud.ooi_C, &cloud.obstacle_C}) {
      for (Eigen::Index k = 0; k < points->cols(); ++k) {
        const Eigen::Vector3d p = points->col(k);
        if (!p.allFinite() || !(p.z() > 1e-6)) continue;
        if (!frustum_seen_) frustum_.tan_half_x = frustum_.tan_half_y = 0.0;
        frustum_seen_ = true;
        frustum_.tan_half_x = std::max(frustum_.tan_half_x, std::abs(p.x() / p.z()));
        frustum_.tan_half_y = std::max(frustum_.tan_half_y, std::abs(p.y() / p.z()));
      }
    }
  }

  // The gain region: about the OOI seen near the ROI centre (the
  // component-wise median of its voxels within map_radius: a false blob or
  // two does not move it), or, before any, about the ROI centre.
  void Region(const Eigen::Vector3d& roi_center_W, MapViewParams* view) const {
    const Eigen::Vector3d reach = Eigen::Vector3d::Constant(params_.map_radius);
    std::vector<Eigen::Vector3d> ooi;
    map_->ForEachOccupied(roi_center_W - reach, roi_center_W + reach, [&](const Eigen::Vector3d& p_W, bool is_ooi) {
      if (is_ooi && (p_W - roi_center_W).norm() <= params_.map_radius) ooi.push_back(p_W);
    });
    view->center_W = roi_center_W;
    view->radius = params_.map_radius;
    if (ooi.empty()) return;
    for (int k = 0; k < 3; ++k) {
      std::vector<double> c(ooi.size());
      for (std::size_t i = 0; i < ooi.size(); ++i) c[i] = ooi[i][k];
      std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(c.size() / 2), c.end());
      view->center_W[k] = c[c.size() / 2];
    }
    view->radius = params_.map_ooi_radius;
  }

  static constexpr int kStallClouds = 3;

  NbvParams params_;
  std::optional<Eigen::Vector3d> goal_W_;  // where the camera goes
  double last_error_{0.0};                 // its distance at the last cloud (m)
  int stall_clouds_{0};                    // clouds running without progress toward it
  bool converged_{false};                  // no candidate improved
  bool moving_{false};
  std::unique_ptr<VoxelMap> map_;  // what it has seen (not with the oracle)
  MapViewParams frustum_;          // its rays' frustum
  bool frustum_seen_{false};       // a cloud has shown it
};

}  // namespace

ControllerEntry NbvEntry() {
  ControllerEntry e;
  e.name = "nbv";
  e.help = "local next-best-view: moves to the nearby view that reveals most on its voxel map";
  e.defaults = ControllerParams::Of(NbvParams());
  e.make = [](const ControllerParams& own) { return std::make_unique<Nbv>(own.As<NbvParams>()); };
  e.variants = {{"oracle", "nbv_oracle", "nbv scoring its views on renderings of the true scene: an upper bound"}};
  e.views = [](const ControllerParams& own) {
    return own.As<NbvParams>().oracle ? ViewNeeds{ViewNeeds::Source::kTruth, 0.0} : ViewNeeds{};
  };
  return e;
}

}  // namespace unveil
