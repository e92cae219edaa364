#include "lib/controller/unveil_task.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "lib/controller/unveil_plus.h"

#include "lib/common/check.h"
#include "lib/common/ticks.h"

namespace unveil {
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
  UNVEIL_THROW_UNLESS(filter_pole < 0.0,
                      "filter_pole must be < 0 (or -inf for no filter), got " << filter_pole);
  UNVEIL_THROW_UNLESS(FindController(controller) != nullptr,
                      "controller must be " << ControllerNames() << ", got '" << controller << "'");
  own.Validate();
}

double UnveilDiagnostics::Own(const std::string& name) const {
  for (const DiagnosticValue& d : own) {
    if (d.name == name) return d.value;
  }
  throw std::out_of_range("the controller has no diagnostic '" + name + "'");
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

UnveilTask::UnveilTask(const UnveilTaskParams& params) : params_(params) {
  params_.Validate();
  controller_ = FindController(params_.controller)->make(params_.own.at(params_.controller));
  // Exact discretisation of ẏ = a(y − u) over one period with u held;
  // exp(−∞) = 0 gives alpha = 1, the pass-through.
  filter_alpha_ = 1.0 - std::exp(params_.filter_pole * params_.control_period);
  timeout_cycles_ = WholePeriods(params_.input_timeout, params_.control_period);
  reset();
}

void UnveilTask::reset() {
  controller_->Reset();
  X_WC_.reset();
  held_.setZero();
  have_roi_ = have_cloud_ = roi_valid_ = false;
  cloud_valid_ = true;
  roi_age_ = cloud_age_ = 0;
  p_r_C_.setZero();
  v_c1_.setZero();
  v_c2_.setZero();
  u_c_.setZero();
  filtered_.setZero();
  output_.setZero();
  diagnostics_ = UnveilDiagnostics();
  diagnostics_.own = controller_->Diagnostics();  // its names from the start
}

void UnveilTask::setRoiCenter(const Eigen::Vector3d& p_r_C) {
  have_roi_ = true;
  roi_age_ = 0;
  roi_valid_ = p_r_C.allFinite();
  if (roi_valid_) p_r_C_ = p_r_C;
}

void UnveilTask::setPoints(const Points3& p_ooi_C, const Points3& p_obstacle_C) {
  setPointsAt(X_WC_.value_or(Eigen::Isometry3d::Identity()), p_ooi_C, p_obstacle_C);
}

void UnveilTask::setPointsAt(const Eigen::Isometry3d& X_WC, const Points3& p_ooi_C, const Points3& p_obstacle_C) {
  int visible = 0;  // usable OOI points in view
  for (Eigen::Index i = 0; i < p_ooi_C.cols(); ++i) visible += UsablePivot(p_ooi_C.col(i)) ? 1 : 0;
  const Eigen::Vector3d nearest_C = NearestObstaclePoint(p_obstacle_C);
  CloudView cloud{X_WC, p_ooi_C, p_obstacle_C, visible, nearest_C, std::nullopt, scorer_, nullptr};
  // The ROI centre was given in the latest pose's frame (the cloud's may be older).
  if (have_roi_ && roi_valid_) cloud.roi_center_W = X_WC_.value_or(X_WC) * p_r_C_;
  cloud.occlusion_field = [this](const Points3& pivots, const Points3& obstacles) {
    return params_.occlusion.reference
               ? ComputeOcclusionField(params_.occlusion, pivots, obstacles)
               : ComputeOcclusionFieldFast(params_.occlusion, pivots, obstacles, &occlusion_workspace_);
  };
  const CloudTerm out = controller_->OnCloud(cloud);
  const OcclusionFieldResult& field = out.field;
  // Every division in the field is guarded, so this cannot happen for finite
  // points; if it ever did, the cloud is refused rather than passed on.
  cloud_valid_ = out.term.allFinite();
  held_ = cloud_valid_ ? out.term : Twist::Zero();
  v_c2_ = held_;  // (the record shows it from this cycle)
  have_cloud_ = true;
  cloud_age_ = 0;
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
  diagnostics_.own = controller_->Diagnostics();
}

void UnveilTask::setCameraPose(const Eigen::Isometry3d& X_WC) {
  X_WC_ = X_WC;
  controller_->OnPose(X_WC);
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
  if (!have_roi_ || roi_age_ > timeout_cycles_) {
    CommandZero(TaskStatus::kNoRoi);
  } else if (!roi_valid_) {
    CommandZero(TaskStatus::kInvalidRoi);
  } else if (!have_cloud_ || cloud_age_ > timeout_cycles_) {
    CommandZero(TaskStatus::kNoCloud);
  } else if (!cloud_valid_) {
    CommandZero(TaskStatus::kInvalidCloud);
  } else {
    const RegionReachingResult reaching = ComputeRegionReaching(params_.reaching, p_r_C_);
    diagnostics_.status = TaskStatus::kOk;
    diagnostics_.theta = reaching.theta;
    diagnostics_.f = reaching.f;
    v_c1_ = reaching.v_c1;
    const CycleView cycle{p_r_C_, X_WC_, params_.control_period};
    v_c2_ = held_ + controller_->PerCycle(cycle);
    // The after-filter term owns its axes: the rest of the term's parts on
    // them are removed before saturation.
    const std::optional<OutputTerm> after = controller_->AfterFilter(cycle);
    Twist after_filter = Twist::Zero();
    if (after) {
      after_filter = after->twist;
      for (int i = 0; i < 6; ++i) {
        if (after->owns[static_cast<std::size_t>(i)]) v_c2_[i] = 0.0;
      }
    }
    u_c_ = v_c1_ + v_c2_ + after_filter;  // eq. (superimposition)
    // Each part is limited on its own first, so that a barrier spike in v_c2
    // (or a far ROI in v_c1) cannot scale the other part away, then the sum.
    double scale_1 = 1.0, scale_2 = 1.0;
    const Twist limited_parts = Saturate(v_c1_, &scale_1) + Saturate(v_c2_, &scale_2);
    double scale_sum = 1.0;
    const Twist limited = Saturate(limited_parts, &scale_sum);
    diagnostics_.saturation_scale = std::min({scale_1, scale_2, scale_sum});
    filtered_ += filter_alpha_ * (limited - filtered_);
    if (after_filter.isZero(0.0)) {
      output_ = Saturate(filtered_, nullptr);
    } else {
      double scale_out = 1.0;
      output_ = Saturate(filtered_ + after_filter, &scale_out);
      diagnostics_.saturation_scale = std::min(diagnostics_.saturation_scale, scale_out);
    }
    v_c2_ += after_filter;  // (as recorded: the term with its after-filter part)
    diagnostics_.own = controller_->Diagnostics();
  }
  diagnostics_.cloud_age = static_cast<double>(cloud_age_) * params_.control_period;
  ++roi_age_;
  ++cloud_age_;

  vpColVector V_C(6);
  for (int i = 0; i < 6; ++i) V_C[i] = output_[i];
  return V_C;
}

Twist UnveilTask::Saturate(const Twist& twist, double* scale) const {
  return SaturateTwist(twist, params_.max_linear_speed, params_.max_angular_speed, scale);
}

}  // namespace unveil
