#pragma once
/// @file
/// The solid shapes a simulated scene is made of, each with a pose, a colour
/// and a label (the OOI or other), as a scene file lists them.

#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "lib/loop/contact.h"

namespace unveil {

enum class PrimitiveShape {
  kSphere,    ///< size.x() = radius
  kBox,       ///< size = half extents along the primitive's x, y, z
  kCylinder,  ///< size.x() = radius, size.z() = half height, axis z
  kCapsule,   ///< size.x() = radius, size.z() = half length of the axis segment, axis z
  kDisc,      ///< a flat elliptic leaf in the primitive's xy plane: size.x(), size.y() semi-axes
};

struct Primitive {
  std::string name;
  PrimitiveShape shape{PrimitiveShape::kSphere};
  Eigen::Isometry3d X_WP{Eigen::Isometry3d::Identity()};  ///< pose in the world
  Eigen::Vector3d size{0.1, 0.1, 0.1};                    ///< see PrimitiveShape (m)
  Eigen::Vector3d color_rgb{0.5, 0.5, 0.5};               ///< diffuse colour, each in [0, 1]
  bool ooi{false};                                        ///< part of the object of interest
  std::optional<ObjectClass> object_class;  ///< for the collision accounting; none: ClassOf()'s default
};

/// The primitive's class for the collision accounting: the OOI's is kOoi;
/// else its own, if set; else a disc is a leaf and anything else rigid.
ObjectClass ClassOf(const Primitive& primitive);

/// Throws InputError naming the primitive and the bad field.
void ValidatePrimitive(const Primitive& primitive);

}  // namespace unveil
