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

// The nearest hit, skipping those where a mesh's material is cut away.
struct ClosestOpaqueCallback : btCollisionWorld::ClosestRayResultCallback {
  ClosestOpaqueCallback(const btVector3& from, const btVector3& to, const std::vector<const TriangleMesh*>* meshes)
      : ClosestRayResultCallback(from, to), mesh_of_body(meshes) {}
  btScalar addSingleResult(btCollisionWorld::LocalRayResult& result, bool normal_in_world) override {
    const int body = result.m_collisionObject->getUserIndex();
    const TriangleMesh* mesh = (*mesh_of_body)[static_cast<std::size_t>(body)];
    int triangle = -1;
    float u = 0.0f, v = 0.0f;
    if (mesh && result.m_localShapeInfo) {
      triangle = result.m_localShapeInfo->m_triangleIndex;
      const auto& t = mesh->triangles[static_cast<std::size_t>(triangle)];
      // The hit's barycentric coordinates (the mesh is in the world frame).
      const btVector3 p = m_rayFromWorld.lerp(m_rayToWorld, result.m_hitFraction);
      const Eigen::Vector3d a = mesh->vertices_W[t[0]].cast<double>(), e1 = mesh->vertices_W[t[1]].cast<double>() - a,
                            e2 = mesh->vertices_W[t[2]].cast<double>() - a, q = FromBt(p) - a;
      const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2), q1 = q.dot(e1), q2 = q.dot(e2);
      const double det = d11 * d22 - d12 * d12;
      if (det > 0.0) {
        u = static_cast<float>((d22 * q1 - d12 * q2) / det);
        v = static_cast<float>((d11 * q2 - d12 * q1) / det);
      }
      const MeshMaterial& m = mesh->materials[mesh->material[static_cast<std::size_t>(triangle)]];
      if (m.cuts() && !m.Opaque(mesh->UvAt(static_cast<std::size_t>(triangle), u, v))) return m_closestHitFraction;
    }
    triangle_ = triangle;
    u_ = u;
    v_ = v;
    return ClosestRayResultCallback::addSingleResult(result, normal_in_world);
  }
  const std::vector<const TriangleMesh*>* mesh_of_body;
  int triangle_{-1};
  float u_{0.0f}, v_{0.0f};
};

}  // namespace

struct SceneWorld::Impl {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &configuration};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btTriangleMesh>> meshes;  // owned by their shapes' users
  // AddMesh(): the meshes, their Bullet views, and each body's mesh (or null).
  std::vector<std::shared_ptr<const TriangleMesh>> triangle_meshes;
  std::vector<std::unique_ptr<btTriangleIndexVertexArray>> mesh_arrays;
  std::vector<const TriangleMesh*> mesh_of_body;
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
    mesh_of_body.push_back(nullptr);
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

int SceneWorld::AddMesh(std::shared_ptr<const TriangleMesh> mesh) {
  ValidateMesh(*mesh);
  btIndexedMesh part;
  part.m_numTriangles = static_cast<int>(mesh->triangles.size());
  part.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(mesh->triangles.data());
  part.m_triangleIndexStride = 3 * static_cast<int>(sizeof(std::uint32_t));
  part.m_numVertices = static_cast<int>(mesh->vertices_W.size());
  part.m_vertexBase = reinterpret_cast<const unsigned char*>(mesh->vertices_W.data());
  part.m_vertexStride = static_cast<int>(sizeof(Eigen::Vector3f));
  part.m_indexType = PHY_INTEGER;
  part.m_vertexType = PHY_FLOAT;
  auto array = std::make_unique<btTriangleIndexVertexArray>();
  array->addIndexedMesh(part, PHY_INTEGER);
  auto shape = std::make_unique<btBvhTriangleMeshShape>(array.get(), true);
  const int index = impl_->AddBody(std::move(shape), Eigen::Isometry3d::Identity());
  impl_->mesh_of_body[static_cast<std::size_t>(index)] = mesh.get();
  impl_->mesh_arrays.push_back(std::move(array));
  impl_->triangle_meshes.push_back(std::move(mesh));
  return index;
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
  ClosestOpaqueCallback callback(from, to, &impl_->mesh_of_body);
  if (exact_rays_) callback.m_flags |= btTriangleRaycastCallback::kF_UseGjkConvexCastRaytest;
  impl_->world.rayTest(from, to, callback);
  if (!callback.hasHit()) return std::nullopt;
  RayHit hit;
  hit.fraction = callback.m_closestHitFraction;
  hit.point_W = FromBt(callback.m_hitPointWorld);
  hit.normal_W = FromBt(callback.m_hitNormalWorld);
  hit.body = callback.m_collisionObject->getUserIndex();
  hit.triangle = callback.triangle_;
  hit.u = callback.u_;
  hit.v = callback.v_;
  return hit;
}

bool SceneWorld::IsSegmentBlocked(const Eigen::Vector3d& from_W,
                                  const Eigen::Vector3d& to_W) const {
  return CastRay(from_W, to_W).has_value();
}

}  // namespace unveil
