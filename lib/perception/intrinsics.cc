#include "lib/perception/intrinsics.h"

#include <cmath>
#include <vector>

#include "lib/common/check.h"
#include "lib/common/yaml_fields.h"

namespace unveil {
namespace {

std::vector<YamlField> Fields(CameraIntrinsics* k) {
  return {{"fx", &k->fx}, {"fy", &k->fy}, {"cx", &k->cx}, {"cy", &k->cy},
          {"depth_scale", &k->depth_scale}};
}

}  // namespace

void CameraIntrinsics::Validate() const {
  for (const auto& [name, value] : {std::pair<const char*, double>{"fx", fx}, {"fy", fy},
                                    {"depth_scale", depth_scale}}) {
    UNVEIL_THROW_UNLESS(std::isfinite(value) && value > 0.0,
                        name << " must be a finite number > 0, got " << value);
  }
  UNVEIL_THROW_UNLESS(std::isfinite(cx), "cx must be finite, got " << cx);
  UNVEIL_THROW_UNLESS(std::isfinite(cy), "cy must be finite, got " << cy);
}

CameraIntrinsics LoadIntrinsics(const std::string& path, const CameraIntrinsics& base) {
  CameraIntrinsics k = base;
  // A frame's intrinsics must all be given: defaults for another resolution
  // would silently skew every point.
  ReadYamlFields(path, Fields(&k), [&k]() { k.Validate(); }, {"fx", "fy", "cx", "cy"});
  return k;
}

void SaveIntrinsics(const std::string& path, const CameraIntrinsics& intrinsics) {
  CameraIntrinsics copy = intrinsics;
  WriteYamlFields(path, Fields(&copy));
}

}  // namespace unveil
