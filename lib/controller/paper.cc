/// @file
/// `paper`: v_c1 + v_c2, the controller of Papageorgiou, Koutras and
/// Doulgeri (the default). Its term is the paper's v_c2 (eqs. 6-12,
/// lib/controller/occlusion_field.h) of the cloud's OOI and obstacle points,
/// held until the next cloud.

#include <memory>

#include "lib/controller/registry.h"

namespace unveil {
namespace {

class Paper final : public Controller {
 public:
  CloudTerm OnCloud(const CloudView& cloud) override {
    CloudTerm out;
    out.field = cloud.occlusion_field(cloud.ooi_C, cloud.obstacle_C);
    out.term = out.field.v_c2;
    return out;
  }
};

}  // namespace

ControllerEntry PaperEntry() {
  ControllerEntry e;
  e.name = "paper";
  e.help = "v_c1 + v_c2, the paper's: the default";
  e.make = [](const ControllerParams&) { return std::make_unique<Paper>(); };
  return e;
}

}  // namespace unveil
