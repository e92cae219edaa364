#pragma once
/// @file
/// The controller seam inside the servo task: what one controller adds to
/// the shared shell (UnveilTask: v_c1, input ageing, saturation, filter and
/// the safety rules). A controller is one file pair under lib/controller/
/// implementing Controller, and one registry entry (registry.h) that names
/// it; nothing else names it.
///
/// Per cloud the shell calls OnCloud() and holds the term it returns until
/// the next cloud (sample-and-hold); per cycle, in normal operation, it adds
/// PerCycle() to the held term, saturates v_c1 and that sum each on its own
/// and then together, filters, and finally adds AfterFilter() (a term that
/// must act on the pose measured this cycle, undelayed by the filter: the
/// roll hold of unveil+).

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "lib/common/yaml_fields.h"
#include "lib/controller/occlusion_field.h"
#include "lib/controller/types.h"

namespace unveil {

class ViewScorer;

/// One named figure of a controller's own diagnostics (e.g. unveil+'s
/// "remembered"), for monitors and the record; a count or a flag is a
/// number too.
struct DiagnosticValue {
  std::string name;  ///< also its column in run.csv and the replay's CSV
  double value{0.0};
  std::string unit{};  ///< SI, "" for counts and flags
};

/// What a controller sees of a cloud.
struct CloudView {
  const Eigen::Isometry3d& X_WC;  ///< the camera pose the cloud was taken from
  const Points3& ooi_C;           ///< its OOI points (camera frame)
  const Points3& obstacle_C;      ///< its obstacle points
  int visible{0};                 ///< usable OOI points (UsablePivot)
  /// The obstacle point nearest the camera centre (NearestObstaclePoint:
  /// +∞ in every coordinate when there is none).
  const Eigen::Vector3d& nearest_C;
  /// The ROI centre in the world from the latest ROI and camera pose, when
  /// both are known and valid.
  std::optional<Eigen::Vector3d> roi_center_W;
  /// The views a scene can render (a simulated scene; nullptr elsewhere).
  const ViewScorer* scorer{nullptr};
  /// The paper's v_c2 (eqs. 6-12) for these pivots and obstacles, evaluated
  /// as the task's parameters say (fast or reference), with its counts.
  std::function<OcclusionFieldResult(const Points3& pivots_C, const Points3& obstacles_C)> occlusion_field;
};

/// What a controller sees each control cycle.
struct CycleView {
  const Eigen::Vector3d& p_r_C;                 ///< the ROI centre (camera frame), valid
  const std::optional<Eigen::Isometry3d>& X_WC;  ///< the camera pose now, when the loop gives it
  double control_period{0.0};                   ///< s this cycle advances
};

/// The term a controller computed from one cloud, held until the next,
/// with the counts the record shows (n, m, pairs, r̂ of the paper's field;
/// a controller that evaluates no pair counts the points: CountPoints()).
struct CloudTerm {
  Twist term{Twist::Zero()};
  OcclusionFieldResult field;
};

/// A term added after the filter, and the axes it owns: the held term's
/// components on those are removed before saturation (the roll hold owns ω_z).
struct OutputTerm {
  Twist twist{Twist::Zero()};
  std::array<bool, 6> owns{};
};

/// The counts of a cloud for a controller that evaluates no pair:
/// `usable_ooi` of its OOI points have a ray, and its finite obstacle points.
OcclusionFieldResult CountPoints(const Points3& p_ooi_C, const Points3& p_obstacle_C, int usable_ooi);

class Controller {
 public:
  virtual ~Controller() = default;
  /// Forgets everything it has seen (the shell's reset()).
  virtual void Reset() {}
  /// The camera pose each cycle, before computeControlLaw(), whatever the
  /// task then commands (a reference taken from the first pose).
  virtual void OnPose(const Eigen::Isometry3d& /*X_WC*/) {}
  /// With each cloud: the term to hold until the next cloud. Throws
  /// InputError when it cannot run here (views it needs and does not have).
  virtual CloudTerm OnCloud(const CloudView& cloud) = 0;
  /// Each cycle of normal operation: added to the held term (zero by default).
  virtual Twist PerCycle(const CycleView& /*cycle*/) { return Twist::Zero(); }
  /// Each cycle of normal operation, after the filter: a term added to the
  /// filter's output and then saturated, whose axes the controller owns
  /// (OutputTerm). Nothing by default.
  virtual std::optional<OutputTerm> AfterFilter(const CycleView& /*cycle*/) { return std::nullopt; }
  /// Its own diagnostics, named (none by default).
  virtual std::vector<DiagnosticValue> Diagnostics() const { return {}; }
};

/// The parameters of one controller, type-erased so that the task's
/// parameters can hold every controller's without naming any: its own
/// struct P, which provides `std::vector<YamlField> Fields()` (the task
/// file's names, bound to its members) and `void Validate() const` (throws
/// InputError naming the field).
class ControllerParams {
 public:
  ControllerParams() = default;
  template <typename P>
  static ControllerParams Of(const P& value) {
    ControllerParams p;
    p.holder_ = std::make_unique<Holder<P>>(value);
    return p;
  }
  ControllerParams(const ControllerParams& other) : holder_(other.holder_ ? other.holder_->Clone() : nullptr) {}
  ControllerParams& operator=(const ControllerParams& other) {
    holder_ = other.holder_ ? other.holder_->Clone() : nullptr;
    return *this;
  }
  ControllerParams(ControllerParams&&) = default;
  ControllerParams& operator=(ControllerParams&&) = default;

  bool empty() const { return holder_ == nullptr; }
  /// The struct; throws std::logic_error if it is not a P.
  template <typename P>
  P& As() {
    return Cast<P>(holder_.get());
  }
  template <typename P>
  const P& As() const {
    return Cast<P>(holder_.get());
  }
  /// Its fields (empty for none), bound to this object's struct.
  std::vector<YamlField> Fields() { return holder_ ? holder_->Fields() : std::vector<YamlField>{}; }
  void Validate() const {
    if (holder_) holder_->Validate();
  }

 private:
  struct Base {
    virtual ~Base() = default;
    virtual std::unique_ptr<Base> Clone() const = 0;
    virtual std::vector<YamlField> Fields() = 0;
    virtual void Validate() const = 0;
  };
  template <typename P>
  struct Holder final : Base {
    explicit Holder(const P& v) : value(v) {}
    std::unique_ptr<Base> Clone() const override { return std::make_unique<Holder<P>>(value); }
    std::vector<YamlField> Fields() override { return value.Fields(); }
    void Validate() const override { value.Validate(); }
    P value;
  };
  template <typename P>
  static P& Cast(Base* base) {
    auto* holder = dynamic_cast<Holder<P>*>(base);
    if (holder == nullptr) throw std::logic_error(std::string("ControllerParams is not a ") + typeid(P).name());
    return holder->value;
  }
  std::unique_ptr<Base> holder_;
};

}  // namespace unveil
