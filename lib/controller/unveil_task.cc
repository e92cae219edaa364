#include "lib/controller/unveil_task.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lib/common/check.h"

namespace unveil {
namespace {

constexpr int kMemoryPoints = 4096;  // unveil+ remembers at most this many OOI voxels

// The counts of a cloud for a controller that evaluates no pair (reach,
// mts): `usable_ooi` of its OOI points have a ray, its finite obstacle points.
OcclusionFieldResult CountPoints(const Points3& p_ooi_C, const Points3& p_obstacle_C, int usable_ooi) {
  OcclusionFieldResult field;
  field.n = usable_ooi;
  field.skipped_ooi = static_cast<int>(p_ooi_C.cols()) - usable_ooi;
  for (Eigen::Index j = 0; j < p_obstacle_C.cols(); ++j) {
    (p_obstacle_C.col(j).allFinite() ? field.m : field.skipped_obstacle) += 1;
  }
  field.min_r_hat = std::numeric_limits<double>::infinity();
  return field;
}

// mts's term (MtsParams): the slope of the least-squares plane through the
// scores f_ij of the 3x3 grid of views, g = (Σ i·f_ij, Σ j·f_ij)/(6·spacing),
// followed at `speed`; zero when every view scores the same.
Twist ClimbTwist(const ViewScorer& scorer, const Eigen::Isometry3d& X_WC, const MtsParams& mts) {
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      const double f = scorer.Score(X_WC * Eigen::Translation3d(i * mts.spacing, j * mts.spacing, 0.0));
      lowest = std::min(lowest, f);
      highest = std::max(highest, f);
      g.x() += i * f;
      g.y() += j * f;
    }
  }
  g /= 6.0 * mts.spacing;
  Twist term = Twist::Zero();
  if (highest > lowest && g.norm() > 0.0) term.head<3>() = mts.speed * g.normalized();
  return term;
}

}  // namespace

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

std::optional<ControllerKind> ParseControllerKind(const std::string& name) {
  if (name == "reach") return ControllerKind::kReach;
  if (name == "paper") return ControllerKind::kPaper;
  if (name == "unveil+") return ControllerKind::kUnveilPlus;
  if (name == "mts") return ControllerKind::kMts;
  if (name == "nbv") return ControllerKind::kNbv;
  return std::nullopt;
}

const char* ControllerName(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kReach:
      return "reach";
    case ControllerKind::kPaper:
      return "paper";
    case ControllerKind::kUnveilPlus:
      return "unveil+";
    case ControllerKind::kMts:
      return "mts";
    case ControllerKind::kNbv:
      return "nbv";
  }
  return "paper";
}

UnveilTaskParams UnveilTaskParams::PaperSimulation() {
  UnveilTaskParams p;
  p.occlusion.d_c = 0.1;
  p.occlusion.d_0 = 0.3;
  p.occlusion.k = 0.04;
  p.reaching.k_p = 5.0;
  p.reaching.k_o = 200.0;
  p.reaching.roi_radius = 3.262;
  p.filter_pole = -10.0;
  // The paper's free-flying camera has no velocity limits. These lie far
  // above its nominal motion (‖v‖ < 1 m/s, ‖ω‖ < 20 rad/s in the study) and
  // only cap the barrier's spikes, so that a 2 ms step stays small.
  p.max_linear_speed = 10.0;
  p.max_angular_speed = 100.0;
  return p;
}

UnveilTaskParams UnveilTaskParams::PaperExperiment() {
  UnveilTaskParams p;
  p.occlusion.d_c = 1e-3;
  p.occlusion.d_0 = 0.01;
  p.occlusion.k = 0.05;
  p.reaching.k_p = 5.0;
  p.reaching.k_o = 5.0;
  p.reaching.roi_radius = 0.5;
  p.filter_pole = -2.5;
  p.control_period = 0.002;
  return p;
}

void UnveilTaskParams::Validate() const {
  auto positive = [](const char* name, double value) {
    UNVEIL_THROW_UNLESS(std::isfinite(value) && value > 0.0,
                        name << " must be a finite number > 0, got " << value);
  };
  positive("d_c", occlusion.d_c);
  positive("d_0", occlusion.d_0);
  positive("k", occlusion.k);
  positive("k_p", reaching.k_p);
  positive("k_o", reaching.k_o);
  positive("roi_radius", reaching.roi_radius);
  positive("max_linear_speed", max_linear_speed);
  positive("max_angular_speed", max_angular_speed);
  positive("control_period", control_period);
  positive("input_timeout", input_timeout);
  UNVEIL_THROW_UNLESS(occlusion.pivot_lever_ratio > 0.0 && occlusion.pivot_lever_ratio < 1.0,
                      "pivot_lever_ratio must be in (0, 1), got " << occlusion.pivot_lever_ratio);
  UNVEIL_THROW_UNLESS(occlusion.r_hat_floor_ratio > 0.0 && occlusion.r_hat_floor_ratio < 1.0,
                      "r_hat_floor_ratio must be in (0, 1), got " << occlusion.r_hat_floor_ratio);
  UNVEIL_THROW_UNLESS(occlusion.threads >= 1 && occlusion.threads <= 64,
                      "vc2_threads must be in [1, 64], got " << occlusion.threads);
  positive("plus_memory_voxel", plus.memory_voxel);
  positive("plus_search_speed", plus.search_speed);
  positive("plus_search_period", plus.search_period);
  positive("plus_k_roll", plus.k_roll);
  UNVEIL_THROW_UNLESS(plus.roll_tolerance >= 0.0 && plus.roll_tolerance < M_PI,
                      "plus_roll_tolerance must be in [0, pi) rad, got " << plus.roll_tolerance);
  positive("plus_margin_distance", plus.margin_distance);
  positive("plus_k_margin", plus.k_margin);
  positive("plus_trim_distance", plus.trim_distance);
  UNVEIL_THROW_UNLESS(plus.memory_sightings >= 1 && plus.memory_sightings <= 1000,
                      "plus_memory_sightings must be in [1, 1000], got " << plus.memory_sightings);
  positive("mts_spacing", mts.spacing);
  positive("mts_speed", mts.speed);
  UNVEIL_THROW_UNLESS(std::isfinite(mts.manipulability_weight) && mts.manipulability_weight >= 0.0,
                      "mts_manipulability_weight must be >= 0, got " << mts.manipulability_weight);
  UNVEIL_THROW_UNLESS(nbv.candidates >= 1 && nbv.candidates <= 1000,
                      "nbv_candidates must be in [1, 1000], got " << nbv.candidates);
  UNVEIL_THROW_UNLESS(nbv.cone > 0.0 && nbv.cone < M_PI, "nbv_cone must be in (0, pi) rad, got " << nbv.cone);
  positive("nbv_speed", nbv.speed);
  positive("nbv_gain", nbv.gain);
  positive("nbv_reached", nbv.reached);
  UNVEIL_THROW_UNLESS(std::isfinite(nbv.min_improvement) && nbv.min_improvement >= 0.0,
                      "nbv_min_improvement must be >= 0, got " << nbv.min_improvement);
  UNVEIL_THROW_UNLESS(filter_pole < 0.0,
                      "filter_pole must be < 0 (or -inf for no filter), got " << filter_pole);
}

std::string ToString(TaskStatus status) {
  switch (status) {
    case TaskStatus::kOk: return "ok";
    case TaskStatus::kNoRoi: return "no_roi";
    case TaskStatus::kInvalidRoi: return "invalid_roi";
    case TaskStatus::kNoCloud: return "no_cloud";
    case TaskStatus::kInvalidCloud: return "invalid_cloud";
  }
  return "unknown";
}

Twist SaturateTwist(const Twist& twist, double max_linear, double max_angular,
                    double* scale) {
  const double v = twist.head<3>().norm();
  const double w = twist.tail<3>().norm();
  double s = 1.0;
  if (v > max_linear) s = max_linear / v;
  if (w > max_angular) s = std::min(s, max_angular / w);
  if (scale != nullptr) *scale = s;
  return s * twist;
}

UnveilTask::UnveilTask(const UnveilTaskParams& params)
    : params_(params), memory_(params.plus.memory_voxel, kMemoryPoints, params.plus.memory_sightings) {
  params_.Validate();
  // Exact discretisation of ẏ = a(y − u) over one period with u held;
  // exp(−∞) = 0 gives alpha = 1, the pass-through.
  filter_alpha_ = 1.0 - std::exp(params_.filter_pole * params_.control_period);
  reset();
}

void UnveilTask::reset() {
  memory_.Clear();
  have_pose_ = have_roll_reference_ = seen_ = false;
  goal_W_.reset();
  converged_ = false;
  search_time_ = 0.0;
  held_.setZero();
  have_roi_ = have_cloud_ = roi_valid_ = false;
  cloud_valid_ = true;
  roi_age_ = cloud_age_ = 0.0;
  p_r_C_.setZero();
  v_c1_.setZero();
  v_c2_.setZero();
  u_c_.setZero();
  filtered_.setZero();
  output_.setZero();
  diagnostics_ = UnveilDiagnostics();
}

void UnveilTask::setRoiCenter(const Eigen::Vector3d& p_r_C) {
  have_roi_ = true;
  roi_age_ = 0.0;
  roi_valid_ = p_r_C.allFinite();
  if (roi_valid_) p_r_C_ = p_r_C;
}

void UnveilTask::setPoints(const Points3& p_ooi_C, const Points3& p_obstacle_C) {
  setPointsAt(have_pose_ ? X_WC_ : Eigen::Isometry3d::Identity(), p_ooi_C, p_obstacle_C);
}

void UnveilTask::setPointsAt(const Eigen::Isometry3d& X_WC, const Points3& p_ooi_C, const Points3& p_obstacle_C) {
  auto evaluate = [this](const Points3& pivots, const Points3& obstacles) {
    return params_.occlusion.reference
               ? ComputeOcclusionField(params_.occlusion, pivots, obstacles)
               : ComputeOcclusionFieldFast(params_.occlusion, pivots, obstacles, &occlusion_workspace_);
  };
  OcclusionFieldResult field;
  int visible = 0;  // usable OOI points in view
  for (Eigen::Index i = 0; i < p_ooi_C.cols(); ++i) visible += UsablePivot(p_ooi_C.col(i)) ? 1 : 0;
  const Eigen::Vector3d nearest_C = NearestObstaclePoint(p_obstacle_C);
  Twist term = Twist::Zero();
  diagnostics_.hidden_pivots = 0;
  diagnostics_.searching = false;
  switch (params_.controller) {
    case ControllerKind::kMts:
      UNVEIL_THROW_UNLESS(scorer_ != nullptr, "the mts controller needs views to score (a simulated scene)");
      term = ClimbTwist(*scorer_, X_WC, params_.mts);
      field = CountPoints(p_ooi_C, p_obstacle_C, visible);
      break;
    case ControllerKind::kNbv: {
      UNVEIL_THROW_UNLESS(scorer_ != nullptr, "the nbv controller needs views to score (a simulated scene)");
      const bool reached = goal_W_ && (*goal_W_ - X_WC.translation()).norm() <= params_.nbv.reached;
      if (have_roi_ && roi_valid_ && !converged_ && (!goal_W_ || reached)) {  // a decision
        // The ROI centre was given in the latest pose's frame (the cloud's may be older).
        const Eigen::Vector3d center_W = (have_pose_ ? X_WC_ : X_WC) * p_r_C_;
        const double current = scorer_->Score(X_WC);
        double best = -std::numeric_limits<double>::infinity();
        Eigen::Vector3d best_W = X_WC.translation();
        for (const Eigen::Isometry3d& pose : NbvCandidates(X_WC, center_W, params_.nbv.candidates, params_.nbv.cone)) {
          const double score = scorer_->Score(pose);
          if (score > best) {
            best = score;
            best_W = pose.translation();
          }
        }
        if (best > current + params_.nbv.min_improvement) {
          goal_W_ = best_W;
        } else {
          goal_W_.reset();
          converged_ = true;
        }
      }
      field = CountPoints(p_ooi_C, p_obstacle_C, visible);
      break;
    }
    case ControllerKind::kReach:  // v_c1 alone: the points only counted
      field = CountPoints(p_ooi_C, p_obstacle_C, visible);
      break;
    case ControllerKind::kPaper:
      field = evaluate(p_ooi_C, p_obstacle_C);
      term = field.v_c2;
      break;
    case ControllerKind::kUnveilPlus: {
      const UnveilPlusParams& plus = params_.plus;
      // (a) The remembered points this cloud does not show act as pivots too.
      const Points3 hidden = plus.memory ? memory_.Hidden(X_WC, p_ooi_C) : Points3(3, 0);
      if (plus.memory) memory_.Add(X_WC, p_ooi_C);
      diagnostics_.hidden_pivots = static_cast<int>(hidden.cols());
      seen_ = visible > 0 || memory_.size() > 0;  // (b) the scan runs while not
      if (hidden.cols() == 0 && !plus.trim) {
        field = evaluate(p_ooi_C, p_obstacle_C);  // the paper's
      } else {
        Points3 pivots(3, p_ooi_C.cols() + hidden.cols());
        pivots << p_ooi_C, hidden;
        field = evaluate(plus.trim ? TrimRays(pivots, plus.trim_distance) : pivots, p_obstacle_C);
        field.n -= static_cast<int>(hidden.cols());
      }
      term = field.v_c2;
      // (d) The margin from the nearest obstacle point.
      if (plus.margin) term += MarginTwist(nearest_C, plus.margin_distance, plus.k_margin);
      diagnostics_.remembered = memory_.size();
      break;
    }
  }
  // Every division in the field is guarded, so this cannot happen for finite
  // points; if it ever did, the cloud is refused rather than passed on.
  cloud_valid_ = term.allFinite();
  held_ = cloud_valid_ ? term : Twist::Zero();
  v_c2_ = held_;  // (the record shows it from this cycle, as before unveil+)
  have_cloud_ = true;
  cloud_age_ = 0.0;
  diagnostics_.n = field.n;
  diagnostics_.m = field.m;
  diagnostics_.skipped_ooi = field.skipped_ooi;
  diagnostics_.skipped_obstacle = field.skipped_obstacle;
  diagnostics_.active_pairs = field.active_pairs;
  diagnostics_.inside_pairs = field.inside_pairs;
  diagnostics_.min_r_hat = field.min_r_hat;
  diagnostics_.nearest_obstacle = nearest_C.norm();
  diagnostics_.omega_norm = field.omega_norm;
  if (!cloud_valid_) diagnostics_.omega_norm.assign(diagnostics_.omega_norm.size(), 0.0);
}

void UnveilTask::setCameraPose(const Eigen::Isometry3d& X_WC) {
  X_WC_ = X_WC;
  have_pose_ = true;
  if (!have_roll_reference_) {
    down_W_ = X_WC.linear().col(1);
    have_roll_reference_ = true;
  }
}

void UnveilTask::CommandZero(TaskStatus why) {
  diagnostics_.status = why;
  v_c1_.setZero();
  u_c_.setZero();
  filtered_.setZero();
  output_.setZero();
  diagnostics_.saturation_scale = 1.0;
}

vpColVector UnveilTask::computeControlLaw() {
  // Ages are sums of control periods: allow for their rounding.
  const double timeout = params_.input_timeout + 1e-9;
  if (!have_roi_ || roi_age_ > timeout) {
    CommandZero(TaskStatus::kNoRoi);
  } else if (!roi_valid_) {
    CommandZero(TaskStatus::kInvalidRoi);
  } else if (!have_cloud_ || cloud_age_ > timeout) {
    CommandZero(TaskStatus::kNoCloud);
  } else if (!cloud_valid_) {
    CommandZero(TaskStatus::kInvalidCloud);
  } else {
    const RegionReachingResult reaching =
        ComputeRegionReaching(params_.reaching, p_r_C_);
    diagnostics_.status = TaskStatus::kOk;
    diagnostics_.theta = reaching.theta;
    diagnostics_.f = reaching.f;
    v_c1_ = reaching.v_c1;
    v_c2_ = held_;
    if (params_.controller == ControllerKind::kNbv && goal_W_ && have_pose_) {  // to the goal
      const Eigen::Vector3d error_W = *goal_W_ - X_WC_.translation();
      const double distance = error_W.norm();
      diagnostics_.searching = distance > 0.0;
      if (distance > 0.0) {
        const double speed = std::min(params_.nbv.speed, params_.nbv.gain * distance);
        v_c2_.head<3>() += X_WC_.linear().transpose() * (speed / distance * error_W);
      }
    }
    if (params_.controller == ControllerKind::kUnveilPlus) {
      const UnveilPlusParams& plus = params_.plus;
      diagnostics_.searching = plus.search && !seen_;
      if (diagnostics_.searching) {  // (b)
        v_c2_ += ScanTwist(p_r_C_, search_time_, plus.search_speed, plus.search_period);
        search_time_ += params_.control_period;
      }
    }
    // (c) The roll hold: the roll is the hold's alone. v_c2's own ω_z is
    // removed (a rotation about the optical axis through the camera centre
    // moves no ray from it, so the unveiling loses nothing), and the hold is
    // added after the saturation of the parts and after the filter, so that
    // neither a barrier spike's scaling nor the filter's lag can take it
    // away: it acts on the roll measured this cycle.
    Twist roll_hold = Twist::Zero();
    if (params_.controller == ControllerKind::kUnveilPlus && params_.plus.roll && have_pose_) {
      const UnveilPlusParams& plus = params_.plus;
      roll_hold = RollHoldTwist(X_WC_.linear(), down_W_, plus.k_roll, plus.roll_tolerance, &diagnostics_.roll);
      v_c2_[5] = 0.0;
    }
    u_c_ = v_c1_ + v_c2_ + roll_hold;  // eq. (superimposition)
    // Each part is limited on its own first, so that a barrier spike in v_c2
    // (or a far ROI in v_c1) cannot scale the other part away, then the sum.
    double scale_1 = 1.0, scale_2 = 1.0;
    const Twist limited_parts = Saturate(v_c1_, &scale_1) + Saturate(v_c2_, &scale_2);
    double scale_sum = 1.0;
    const Twist limited = Saturate(limited_parts, &scale_sum);
    diagnostics_.saturation_scale = std::min({scale_1, scale_2, scale_sum});
    filtered_ += filter_alpha_ * (limited - filtered_);
    if (roll_hold[5] == 0.0) {
      output_ = Saturate(filtered_, nullptr);
    } else {
      double scale_out = 1.0;
      output_ = Saturate(filtered_ + roll_hold, &scale_out);
      diagnostics_.saturation_scale = std::min(diagnostics_.saturation_scale, scale_out);
    }
    v_c2_ += roll_hold;  // (as recorded: the second term with its roll)
  }
  diagnostics_.cloud_age = cloud_age_;
  roi_age_ += params_.control_period;
  cloud_age_ += params_.control_period;

  vpColVector V_C(6);
  for (int i = 0; i < 6; ++i) V_C[i] = output_[i];
  return V_C;
}

Twist UnveilTask::Saturate(const Twist& twist, double* scale) const {
  return SaturateTwist(twist, params_.max_linear_speed, params_.max_angular_speed, scale);
}

}  // namespace unveil
