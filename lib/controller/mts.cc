#include "lib/controller/mts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "lib/common/check.h"
#include "lib/controller/registry.h"
#include "lib/controller/view_scorer.h"

namespace unveil {

std::vector<YamlField> MtsParams::Fields() {
  return {{"mts_spacing", &spacing}, {"mts_speed", &speed}, {"mts_manipulability_weight", &manipulability_weight}};
}

void MtsParams::Validate() const {
  UNVEIL_THROW_UNLESS(std::isfinite(spacing) && spacing > 0.0, "mts_spacing must be a finite number > 0, got " << spacing);
  UNVEIL_THROW_UNLESS(std::isfinite(speed) && speed > 0.0, "mts_speed must be a finite number > 0, got " << speed);
  UNVEIL_THROW_UNLESS(std::isfinite(manipulability_weight) && manipulability_weight >= 0.0,
                      "mts_manipulability_weight must be >= 0, got " << manipulability_weight);
}

namespace {

// The slope of the least-squares plane through the scores f_ij of the 3x3
// grid of views, g = (Σ i·f_ij, Σ j·f_ij)/(6·spacing), followed at `speed`;
// zero when every view scores the same.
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

class Mts final : public Controller {
 public:
  explicit Mts(const MtsParams& params) : params_(params) {}
  CloudTerm OnCloud(const CloudView& cloud) override {
    UNVEIL_THROW_UNLESS(cloud.scorer != nullptr, "the mts controller needs views to score (a simulated scene)");
    CloudTerm out;
    out.term = ClimbTwist(*cloud.scorer, cloud.X_WC, params_);
    out.field = CountPoints(cloud.ooi_C, cloud.obstacle_C, cloud.visible);
    return out;
  }

 private:
  MtsParams params_;
};

}  // namespace

ControllerEntry MtsEntry() {
  ControllerEntry e;
  e.name = "mts";
  e.help = "3D-Move-to-See-style: climbs the OOI pixels of nine views";
  e.defaults = ControllerParams::Of(MtsParams());
  e.make = [](const ControllerParams& own) { return std::make_unique<Mts>(own.As<MtsParams>()); };
  e.views = [](const ControllerParams& own) {
    return ViewNeeds{ViewNeeds::Source::kSegmented, own.As<MtsParams>().manipulability_weight};
  };
  return e;
}

}  // namespace unveil
