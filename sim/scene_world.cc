#include "sim/scene_world.h"

#include <cmath>
#include <vector>

#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>
#include <btBulletCollisionCommon.h>

#include "lib/common/check.h"

namespace unveil {
namespace {

btVector3 ToBt(const Eigen::Vector3d& p) {
  return btVector3(static_cast<btScalar>(p.x()), static_cast<btScalar>(p.y()),
                   static_cast<btScalar>(p.z()));
}
Eigen::Vector3d FromBt(const btVector3& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

struct SceneWorld::Impl {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &configuration};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btTriangleMesh>> meshes;  // owned by their shapes' users
  std::vector<std::unique_ptr<btCollisionObject>> objects;
  // Analytic copies for the "starts inside" rule: Bullet 3.24's rayTest
  // reports no hit on a sphere that contains the ray's start (measured).
  struct Sphere {
    Eigen::Vector3d center;
    double radius;
    int body;
  };
  std::vector<Sphere> spheres;

  ~Impl() {
    for (auto& object : objects) world.removeCollisionObject(object.get());
  }

  // Places `shape` at X_WP in the world; returns its body index.
  int AddBody(std::unique_ptr<btCollisionShape> shape, const Eigen::Isometry3d& X_WP) {
    auto object = std::make_unique<btCollisionObject>();
    btTransform pose;
    const Eigen::Quaterniond q(X_WP.linear());
    pose.setRotation(btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()),
                                  static_cast<btScalar>(q.z()), static_cast<btScalar>(q.w())));
    pose.setOrigin(ToBt(X_WP.translation()));
    object->setWorldTransform(pose);
    object->setCollisionShape(shape.get());
    const int index = static_cast<int>(objects.size());
    object->setUserIndex(index);
    world.addCollisionObject(object.get());
    shapes.push_back(std::move(shape));
    objects.push_back(std::move(object));
    return index;
  }
};

SceneWorld::SceneWorld() : impl_(std::make_unique<Impl>()) {}
SceneWorld::~SceneWorld() = default;

int SceneWorld::AddSphere(const Eigen::Vector3d& center_W, double radius) {
  UNVEIL_THROW_UNLESS(std::isfinite(radius) && radius > 0.0,
                      "sphere radius must be > 0, got " << radius);
  UNVEIL_THROW_UNLESS(center_W.allFinite(), "sphere centre must be finite, got "
                                                << center_W.transpose());
  const int index = impl_->AddBody(std::make_unique<btSphereShape>(static_cast<btScalar>(radius)),
                                   Eigen::Translation3d(center_W) * Eigen::Isometry3d::Identity());
  impl_->spheres.push_back({center_W, radius, index});
  return index;
}

int SceneWorld::AddPrimitive(const Primitive& primitive) {
  ValidatePrimitive(primitive);
  const Eigen::Vector3d& s = primitive.size;
  if (primitive.shape == PrimitiveShape::kSphere) {
    return AddSphere(primitive.X_WP.translation(), s.x());  // orientation is moot
  }
  std::unique_ptr<btCollisionShape> shape;
  switch (primitive.shape) {
    case PrimitiveShape::kBox:
      shape = std::make_unique<btBoxShape>(ToBt(s));
      break;
    case PrimitiveShape::kCylinder:
      shape = std::make_unique<btCylinderShapeZ>(ToBt(Eigen::Vector3d(s.x(), s.x(), s.z())));
      break;
    case PrimitiveShape::kCapsule:
      shape = std::make_unique<btCapsuleShapeZ>(static_cast<btScalar>(s.x()),
                                                static_cast<btScalar>(2.0 * s.z()));
      break;
    case PrimitiveShape::kDisc: {
      // An elliptic fan of 32 triangles: exact ray-triangle tests, no margin.
      auto mesh = std::make_unique<btTriangleMesh>();
      const int sectors = 32;
      for (int k = 0; k < sectors; ++k) {
        const double a0 = 2 * M_PI * k / sectors, a1 = 2 * M_PI * (k + 1) / sectors;
        mesh->addTriangle(btVector3(0, 0, 0),
                          ToBt(Eigen::Vector3d(s.x() * std::cos(a0), s.y() * std::sin(a0), 0)),
                          ToBt(Eigen::Vector3d(s.x() * std::cos(a1), s.y() * std::sin(a1), 0)));
      }
      shape = std::make_unique<btBvhTriangleMeshShape>(mesh.get(), true);
      impl_->meshes.push_back(std::move(mesh));
      break;
    }
    case PrimitiveShape::kSphere:
      break;
  }
  return impl_->AddBody(std::move(shape), primitive.X_WP);
}

int SceneWorld::num_bodies() const { return static_cast<int>(impl_->objects.size()); }

std::optional<RayHit> SceneWorld::CastRay(const Eigen::Vector3d& from_W,
                                          const Eigen::Vector3d& to_W) const {
  for (const auto& s : impl_->spheres) {
    if ((from_W - s.center).squaredNorm() < s.radius * s.radius) {
      RayHit hit;
      hit.point_W = from_W;
      hit.normal_W = (from_W - s.center).normalized();
      hit.body = s.body;
      return hit;
    }
  }
  const btVector3 from = ToBt(from_W);
  const btVector3 to = ToBt(to_W);
  btCollisionWorld::ClosestRayResultCallback callback(from, to);
  if (exact_rays_) callback.m_flags |= btTriangleRaycastCallback::kF_UseGjkConvexCastRaytest;
  impl_->world.rayTest(from, to, callback);
  if (!callback.hasHit()) return std::nullopt;
  RayHit hit;
  hit.fraction = callback.m_closestHitFraction;
  hit.point_W = FromBt(callback.m_hitPointWorld);
  hit.normal_W = FromBt(callback.m_hitNormalWorld);
  hit.body = callback.m_collisionObject->getUserIndex();
  return hit;
}

bool SceneWorld::IsSegmentBlocked(const Eigen::Vector3d& from_W,
                                  const Eigen::Vector3d& to_W) const {
  return CastRay(from_W, to_W).has_value();
}

}  // namespace unveil
