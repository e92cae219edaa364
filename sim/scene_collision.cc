#include "sim/scene_collision.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <vector>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/broadphase/default_broadphase_callbacks.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/ellipsoid.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "sim/triangle_tree.h"

namespace unveil {
namespace {

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

Geometry ShapeOf(const Primitive& p) {
  switch (p.shape) {
    case PrimitiveShape::kSphere: return std::make_shared<fcl::Sphered>(p.size.x());
    case PrimitiveShape::kBox: return std::make_shared<fcl::Boxd>(2.0 * p.size);
    case PrimitiveShape::kCylinder: return std::make_shared<fcl::Cylinderd>(p.size.x(), 2.0 * p.size.z());
    case PrimitiveShape::kCapsule: return std::make_shared<fcl::Capsuled>(p.size.x(), 2.0 * p.size.z());
    case PrimitiveShape::kDisc:
      return std::make_shared<fcl::Ellipsoidd>(p.size.x(), p.size.y(), kDiscHalfThickness);
  }
  return nullptr;
}

// A capsule's FCL pose: centred on its segment, its z along it.
fcl::Transform3d CapsulePose(const Capsule& c) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = 0.5 * (c.a_W + c.b_W);
  const Eigen::Vector3d axis = c.b_W - c.a_W;
  if (axis.norm() > 1e-12) {
    X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  }
  return X;
}

// A primitive whose signed distance to a capsule has a closed form
// (lib/robot/convex_distance.h): a sphere, a capsule (segments) or a box.
struct ClosedForm {
  bool box{false};
  Capsule capsule;  // a sphere: a capsule of no length
  Box solid;
};

std::optional<ClosedForm> ClosedFormOf(const Primitive& p) {
  ClosedForm c;
  switch (p.shape) {
    case PrimitiveShape::kSphere:
      c.capsule = {p.X_WP.translation(), p.X_WP.translation(), p.size.x()};
      return c;
    case PrimitiveShape::kCapsule:
      c.capsule = {p.X_WP * Eigen::Vector3d(0, 0, -p.size.z()), p.X_WP * Eigen::Vector3d(0, 0, p.size.z()),
                   p.size.x()};
      return c;
    case PrimitiveShape::kBox:
      c.box = true;
      c.solid = {p.X_WP, p.size};
      return c;
    default:
      return std::nullopt;
  }
}

}  // namespace

struct SceneCollision::Impl {
  // Each class's primitives, their geometry kept alive here, in FCL's
  // broad phase (a primitive's geometry's user data points to its closed
  // form, if any); its meshes' triangles in one tree.
  struct Group {
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
    std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> manager;
    std::unique_ptr<TriangleTree> tree;
    int meshes{0};
  };
  std::array<Group, kObjectClassCount> groups;
  std::vector<std::unique_ptr<ClosedForm>> closed_forms;
};

namespace {

// The penetration of `body` into the scene object `o` in contact: the
// closed form for a robot capsule against a sphere, capsule or box (FCL's
// EPA gave depths of 0.7 m against a 4 cm thick table), else FCL's contact.
double Penetration(const PlacedBody& body, const fcl::CollisionGeometryd* o, double fcl_depth) {
  const auto* c = static_cast<const ClosedForm*>(o->getUserData());
  if (c == nullptr || body.shape != BodyShape::kCapsule) return fcl_depth;
  return std::max(0.0, -(c->box ? SignedDistance(body.capsule, c->solid) : SignedDistance(body.capsule, c->capsule)));
}

}  // namespace

SceneCollision::SceneCollision(const SceneGeometry& geometry) : impl_(std::make_unique<Impl>()) {
  for (const Primitive& p : geometry.primitives) {
    const Geometry shape = ShapeOf(p);
    shape->setUserData(nullptr);
    if (const std::optional<ClosedForm> closed = ClosedFormOf(p)) {
      impl_->closed_forms.push_back(std::make_unique<ClosedForm>(*closed));
      shape->setUserData(impl_->closed_forms.back().get());
    }
    auto object = std::make_unique<fcl::CollisionObjectd>(shape, fcl::Transform3d(p.X_WP.matrix()));
    impl_->groups[static_cast<std::size_t>(ClassOf(p))].objects.push_back(std::move(object));
  }
  // Each class's triangles, of every mesh, in one tree; a mesh counts once
  // in each class it has triangles of.
  std::array<std::vector<Triangle>, kObjectClassCount> triangles;
  for (const auto& mesh : geometry.meshes) {
    std::array<bool, kObjectClassCount> has{};
    for (std::size_t t = 0; t < mesh->triangles.size(); ++t) {
      const auto c = static_cast<std::size_t>(ClassOf(mesh->materials[mesh->material[t]]));
      const auto& tri = mesh->triangles[t];
      triangles[c].push_back({mesh->vertices_W[tri[0]].cast<double>(), mesh->vertices_W[tri[1]].cast<double>(),
                              mesh->vertices_W[tri[2]].cast<double>()});
      has[c] = true;
    }
    for (std::size_t c = 0; c < has.size(); ++c) impl_->groups[c].meshes += has[c] ? 1 : 0;
  }
  for (std::size_t c = 0; c < triangles.size(); ++c) {
    if (!triangles[c].empty()) impl_->groups[c].tree = std::make_unique<TriangleTree>(std::move(triangles[c]));
  }
  for (Impl::Group& group : impl_->groups) {
    group.manager = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
    for (auto& object : group.objects) {
      object->computeAABB();
      group.manager->registerObject(object.get());
    }
    group.manager->setup();
  }
}

SceneCollision::~SceneCollision() = default;

int SceneCollision::objects(ObjectClass object_class) const {
  const Impl::Group& group = impl_->groups[static_cast<std::size_t>(object_class)];
  return static_cast<int>(group.objects.size()) + group.meshes;
}

std::array<double, kObjectClassCount> SceneCollision::Clearance(const PlacedBody& body) const {
  std::array<double, kObjectClassCount> clearance;
  clearance.fill(std::numeric_limits<double>::infinity());
  for (int c = 0; c < kObjectClassCount; ++c) {
    const Impl::Group& group = impl_->groups[static_cast<std::size_t>(c)];
    if (group.tree) clearance[static_cast<std::size_t>(c)] = group.tree->SignedDistance(body);
  }
  // The primitives through FCL; a scene of meshes alone builds no FCL query.
  const bool primitives = std::any_of(impl_->groups.begin(), impl_->groups.end(),
                                      [](const Impl::Group& g) { return !g.objects.empty(); });
  if (!primitives) return clearance;
  Geometry shape;
  fcl::Transform3d X;
  if (body.shape == BodyShape::kCapsule) {
    shape = std::make_shared<fcl::Capsuled>(body.capsule.radius, (body.capsule.b_W - body.capsule.a_W).norm());
    X = CapsulePose(body.capsule);
  } else {
    shape = std::make_shared<fcl::Boxd>(2.0 * body.box.half_extents);
    X = fcl::Transform3d(body.box.X_WB.matrix());
  }
  fcl::CollisionObjectd query(shape, X);
  query.computeAABB();
  for (int c = 0; c < kObjectClassCount; ++c) {
    const Impl::Group& group = impl_->groups[static_cast<std::size_t>(c)];
    if (group.objects.empty()) continue;
    fcl::DefaultDistanceData<double> distance;
    group.manager->distance(&query, &distance, fcl::DefaultDistanceFunction<double>);
    double d = distance.result.min_distance;
    if (d <= 0.0) {
      // In contact: minus the deepest penetration of its contacts.
      fcl::DefaultCollisionData<double> contact;
      contact.request.enable_contact = true;
      contact.request.num_max_contacts = 1000;
      group.manager->collide(&query, &contact, fcl::DefaultCollisionFunction<double>);
      double depth = 0.0;
      for (std::size_t i = 0; i < contact.result.numContacts(); ++i) {
        const fcl::Contactd& k = contact.result.getContact(i);
        const fcl::CollisionGeometryd* scene_object = k.o1 == shape.get() ? k.o2 : k.o1;
        depth = std::max(depth, Penetration(body, scene_object, k.penetration_depth));
      }
      d = -depth;
    }
    clearance[static_cast<std::size_t>(c)] = std::min(clearance[static_cast<std::size_t>(c)], d);
  }
  return clearance;
}

ContactStep ContactAt(const SceneCollision& scene, const Ur5eModel& model, const std::vector<RobotBody>& bodies,
                      const std::vector<std::pair<int, int>>& self_pairs, const Joints& q) {
  const std::vector<PlacedBody> placed = PlaceBodies(model, bodies, q);
  std::vector<BodyClearance> all(bodies.size());
  for (const auto& [i, j] : self_pairs) {
    const double d = SignedDistance(placed[static_cast<std::size_t>(i)], placed[static_cast<std::size_t>(j)]);
    all[static_cast<std::size_t>(i)].to_self = std::min(all[static_cast<std::size_t>(i)].to_self, d);
    all[static_cast<std::size_t>(j)].to_self = std::min(all[static_cast<std::size_t>(j)].to_self, d);
  }
  ContactStep contact;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    if (bodies[b].fixed()) continue;  // the base stands where it was put
    all[b].to_class = scene.Clearance(placed[b]);
    contact.bodies.push_back(all[b]);
  }
  return contact;
}

}  // namespace unveil
