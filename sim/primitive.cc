#include "sim/primitive.h"

#include <cmath>

#include "lib/common/check.h"

namespace unveil {

ObjectClass ClassOf(const Primitive& p) {
  if (p.ooi) return ObjectClass::kOoi;
  if (p.object_class) return *p.object_class;
  return p.shape == PrimitiveShape::kDisc ? ObjectClass::kLeaf : ObjectClass::kRigid;
}

void ValidatePrimitive(const Primitive& p) {
  const std::string who = "primitive '" + p.name + "'";
  UNVEIL_THROW_UNLESS(p.X_WP.matrix().allFinite(), who << ": pose must be finite");
  UNVEIL_THROW_UNLESS(p.size.allFinite(), who << ": size must be finite, got " << p.size.transpose());
  auto positive = [&](const char* field, double value) {
    UNVEIL_THROW_UNLESS(value > 0.0, who << ": " << field << " must be > 0, got " << value);
  };
  switch (p.shape) {
    case PrimitiveShape::kSphere: positive("radius", p.size.x()); break;
    case PrimitiveShape::kBox:
      positive("half extent x", p.size.x());
      positive("half extent y", p.size.y());
      positive("half extent z", p.size.z());
      break;
    case PrimitiveShape::kCylinder:
    case PrimitiveShape::kCapsule:
      positive("radius", p.size.x());
      positive("half length", p.size.z());
      break;
    case PrimitiveShape::kDisc:
      positive("semi-axis x", p.size.x());
      positive("semi-axis y", p.size.y());
      break;
  }
  UNVEIL_THROW_UNLESS((p.color_rgb.array() >= 0.0).all() && (p.color_rgb.array() <= 1.0).all(),
                      who << ": colour components must be in [0, 1], got " << p.color_rgb.transpose());
}

}  // namespace unveil
