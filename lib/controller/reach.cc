/// @file
/// `reach`: v_c1 alone (ROI reaching and centring), the floor every method
/// must beat. Its term is zero; the cloud's points are only counted.

#include <memory>

#include "lib/controller/registry.h"

namespace unveil {
namespace {

class Reach final : public Controller {
 public:
  CloudTerm OnCloud(const CloudView& cloud) override {
    CloudTerm out;
    out.field = CountPoints(cloud.ooi_C, cloud.obstacle_C, cloud.visible);
    return out;
  }
};

}  // namespace

ControllerEntry ReachEntry() {
  ControllerEntry e;
  e.name = "reach";
  e.help = "v_c1 alone";
  e.make = [](const ControllerParams&) { return std::make_unique<Reach>(); };
  return e;
}

}  // namespace unveil
