#include "sim/embree_scene.h"

#include <limits>
#include <stdexcept>
#include <string>

#include <embree3/rtcore.h>
#include <Eigen/Geometry>

#include "sim/primitive_intersect.h"

namespace unveil {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr int kPacket = 16;

// Embree's context, with the rays in double precision (one origin, a
// direction per lane of the packet) and each lane's nearest primitive hit
// so far (the user geometry's callback writes them).
struct RayContext {
  RTCIntersectContext embree;  // first: Embree passes a pointer to it
  Eigen::Vector3d o;
  Eigen::Vector3d d[kPacket];
  double t_max{0.0};
  double primitive_t[kPacket];
  int primitive[kPacket];
  Eigen::Vector3d primitive_normal_W[kPacket];
  RayContext() {
    for (int i = 0; i < kPacket; ++i) {
      primitive_t[i] = kInf;
      primitive[i] = -1;
    }
  }
};

struct PrimitiveSet {
  std::vector<Primitive> primitives;
  std::vector<Eigen::Isometry3d> X_PW;
};

void PrimitiveBounds(const RTCBoundsFunctionArguments* args) {
  const auto* set = static_cast<const PrimitiveSet*>(args->geometryUserPtr);
  const Primitive& p = set->primitives[args->primID];
  const Eigen::Vector3d half = p.X_WP.linear().cwiseAbs() * PrimitiveHalfExtents(p);
  const Eigen::Vector3d centre = p.X_WP.translation();
  // Padded for the bounds' single precision.
  const double pad = 1e-5 + 1e-6 * (centre.cwiseAbs().maxCoeff() + half.maxCoeff());
  const Eigen::Vector3f lo = ((centre - half).array() - pad).matrix().cast<float>();
  const Eigen::Vector3f hi = ((centre + half).array() + pad).matrix().cast<float>();
  RTCBounds* b = args->bounds_o;
  b->lower_x = lo.x();
  b->lower_y = lo.y();
  b->lower_z = lo.z();
  b->upper_x = hi.x();
  b->upper_y = hi.y();
  b->upper_z = hi.z();
}

void PrimitiveIntersect(const RTCIntersectFunctionNArguments* args) {
  const auto* set = static_cast<const PrimitiveSet*>(args->geometryUserPtr);
  auto* context = reinterpret_cast<RayContext*>(args->context);
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, args->N);
  const unsigned k = args->primID;
  const Eigen::Isometry3d& X_PW = set->X_PW[k];
  const Eigen::Vector3d o_P = X_PW * context->o;
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    // The lane of our packet this ray is (Embree may pass it in a packet of
    // another width): its id.
    const unsigned lane = RTCRayN_id(ray, args->N, i);
    Eigen::Vector3d n_P = Eigen::Vector3d::Zero();
    // The segment o + s·t_max·d, s ∈ [0, 1], in the primitive's frame: the
    // analytic engine's parametrisation, so that both give the same hits.
    const double s = IntersectPrimitiveLocal(set->primitives[k], o_P, X_PW.linear() * (context->d[lane] * context->t_max),
                                             &n_P);
    if (!(s <= 1.0)) continue;
    const double t = s * context->t_max;
    if (t > context->primitive_t[lane] ||
        (t == context->primitive_t[lane] && static_cast<int>(k) > context->primitive[lane])) {
      continue;
    }
    if (static_cast<float>(t) > RTCRayN_tfar(ray, args->N, i)) continue;  // a triangle is nearer
    context->primitive_t[lane] = t;
    context->primitive[lane] = static_cast<int>(k);
    context->primitive_normal_W[lane] = X_PW.linear().transpose() * n_P;
    RTCRayN_tfar(ray, args->N, i) = static_cast<float>(t);
    RTCHitN_geomID(hit, args->N, i) = args->geomID;
    RTCHitN_primID(hit, args->N, i) = k;
    RTCHitN_u(hit, args->N, i) = RTCHitN_v(hit, args->N, i) = 0.0f;
    RTCHitN_instID(hit, args->N, i, 0) = RTC_INVALID_GEOMETRY_ID;
  }
}

// The alpha cut: a hit where the material is transparent is not one.
void CutFilter(const RTCFilterFunctionNArguments* args) {
  const auto* mesh = static_cast<const TriangleMesh*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned triangle = RTCHitN_primID(args->hit, args->N, i);
    const MeshMaterial& m = mesh->materials[mesh->material[triangle]];
    if (!m.cuts()) continue;
    const Eigen::Vector2f uv = mesh->UvAt(triangle, RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i));
    if (!m.Opaque(uv)) args->valid[i] = 0;
  }
}

void ThrowOnError(RTCDevice device, const char* what) {
  const RTCError error = rtcGetDeviceError(device);
  if (error != RTC_ERROR_NONE) {
    throw std::runtime_error(std::string("Embree: ") + what + " failed with error " +
                             std::to_string(static_cast<int>(error)));
  }
}

}  // namespace

struct EmbreeScene::Impl {
  RTCDevice device{nullptr};
  RTCScene scene{nullptr};
  PrimitiveSet primitives;
  std::vector<std::shared_ptr<const TriangleMesh>> meshes;
  unsigned primitive_geometry{RTC_INVALID_GEOMETRY_ID};
  std::vector<unsigned> mesh_of_geometry;  // geomID -> mesh index, or −1

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

EmbreeScene::EmbreeScene(const SceneGeometry& geometry) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  // One build thread: the build is then the same on every machine, and it
  // stays inside the threads the sanitizers see.
  s.device = rtcNewDevice("threads=1,set_affinity=0");
  if (!s.device) throw std::runtime_error("Embree: rtcNewDevice failed");
  s.scene = rtcNewScene(s.device);
  s.primitives.primitives = geometry.primitives;
  s.meshes = geometry.meshes;
  if (!geometry.primitives.empty()) {
    for (const Primitive& p : geometry.primitives) {
      ValidatePrimitive(p);
      s.primitives.X_PW.push_back(p.X_WP.inverse());
    }
    RTCGeometry g = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, static_cast<unsigned>(geometry.primitives.size()));
    rtcSetGeometryUserData(g, &s.primitives);
    rtcSetGeometryBoundsFunction(g, PrimitiveBounds, nullptr);
    rtcSetGeometryIntersectFunction(g, PrimitiveIntersect);
    rtcCommitGeometry(g);
    s.primitive_geometry = rtcAttachGeometry(s.scene, g);
    rtcReleaseGeometry(g);
  }
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    const TriangleMesh& mesh = *s.meshes[i];
    ValidateMesh(mesh);
    RTCGeometry g = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                 3 * sizeof(float), mesh.vertices_W.size()));
    for (std::size_t v = 0; v < mesh.vertices_W.size(); ++v) {
      for (int c = 0; c < 3; ++c) vertices[3 * v + static_cast<std::size_t>(c)] = mesh.vertices_W[v][c];
    }
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(unsigned), mesh.triangles.size()));
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      for (int c = 0; c < 3; ++c) indices[3 * t + static_cast<std::size_t>(c)] = mesh.triangles[t][static_cast<std::size_t>(c)];
    }
    bool cuts = false;
    for (const MeshMaterial& m : mesh.materials) cuts = cuts || m.cuts();
    if (cuts) {
      rtcSetGeometryUserData(g, const_cast<TriangleMesh*>(&mesh));
      rtcSetGeometryIntersectFilterFunction(g, CutFilter);
    }
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(s.scene, g);
    rtcReleaseGeometry(g);
    if (s.mesh_of_geometry.size() <= id) s.mesh_of_geometry.resize(id + 1, RTC_INVALID_GEOMETRY_ID);
    s.mesh_of_geometry[id] = static_cast<unsigned>(i);
  }
  rtcCommitScene(s.scene);
  ThrowOnError(s.device, "building the scene");
}

EmbreeScene::~EmbreeScene() = default;

namespace {

// Lane i's hit of a ray that Embree found to meet geometry `id` (triangle
// primID at (u, v), or a primitive the context holds).
SurfaceHit HitOf(const EmbreeScene::Impl& s, const RayContext& context, int i, unsigned id, unsigned primID, float u,
                 float v, float tfar) {
  SurfaceHit hit;
  if (id == s.primitive_geometry) {
    const Primitive& p = s.primitives.primitives[static_cast<std::size_t>(context.primitive[i])];
    hit.t = context.primitive_t[i];
    hit.normal_W = context.primitive_normal_W[i];
    hit.color_rgb = p.color_rgb;
    hit.ooi = p.ooi;
    hit.primitive = context.primitive[i];
    return hit;
  }
  const unsigned mesh_index = s.mesh_of_geometry[id];
  const TriangleMesh& mesh = *s.meshes[mesh_index];
  const auto& triangle = mesh.triangles[primID];
  const Eigen::Vector3d v0 = mesh.vertices_W[triangle[0]].cast<double>();
  const Eigen::Vector3d n = (mesh.vertices_W[triangle[1]].cast<double>() - v0)
                                .cross(mesh.vertices_W[triangle[2]].cast<double>() - v0);
  const Eigen::Vector3d& d = context.d[i];
  const double dn = d.dot(n);
  // The distance on the triangle's plane in double (Embree's is single precision).
  hit.t = dn != 0.0 ? (v0 - context.o).dot(n) / dn : static_cast<double>(tfar);
  if (!(hit.t >= 0.0 && hit.t <= context.t_max)) hit.t = static_cast<double>(tfar);
  hit.normal_W = n;
  const MeshMaterial& m = mesh.materials[mesh.material[primID]];
  hit.color_rgb = m.ColorAt(mesh.UvAt(primID, u, v));
  hit.ooi = m.ooi;
  hit.mesh = static_cast<int>(mesh_index);
  hit.triangle = primID;
  return hit;
}

}  // namespace

std::optional<SurfaceHit> EmbreeScene::Intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                                 double t_max) const {
  const Impl& s = *impl_;
  RayContext context;
  rtcInitIntersectContext(&context.embree);
  context.o = o;
  context.d[0] = d;
  context.t_max = t_max;
  RTCRayHit rayhit;
  rayhit.ray.org_x = static_cast<float>(o.x());
  rayhit.ray.org_y = static_cast<float>(o.y());
  rayhit.ray.org_z = static_cast<float>(o.z());
  rayhit.ray.dir_x = static_cast<float>(d.x());
  rayhit.ray.dir_y = static_cast<float>(d.y());
  rayhit.ray.dir_z = static_cast<float>(d.z());
  rayhit.ray.tnear = 0.0f;
  rayhit.ray.tfar = static_cast<float>(t_max);
  rayhit.ray.mask = 0xFFFFFFFFu;
  rayhit.ray.time = 0.0f;
  rayhit.ray.flags = 0;
  rayhit.ray.id = 0;  // the lane
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(s.scene, &context.embree, &rayhit);
  if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  return HitOf(s, context, 0, rayhit.hit.geomID, rayhit.hit.primID, rayhit.hit.u, rayhit.hit.v, rayhit.ray.tfar);
}

void EmbreeScene::IntersectPacket(const Eigen::Vector3d& o, const Eigen::Vector3d* d, int count, double t_max,
                                  std::optional<SurfaceHit>* hits) const {
  const Impl& s = *impl_;
  RayContext context;
  rtcInitIntersectContext(&context.embree);
  context.embree.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  context.o = o;
  context.t_max = t_max;
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[kPacket];
  for (int i = 0; i < kPacket; ++i) {
    const bool used = i < count;
    valid[i] = used ? -1 : 0;
    context.d[i] = used ? d[i] : Eigen::Vector3d::UnitZ();
    packet.ray.org_x[i] = static_cast<float>(o.x());
    packet.ray.org_y[i] = static_cast<float>(o.y());
    packet.ray.org_z[i] = static_cast<float>(o.z());
    packet.ray.dir_x[i] = static_cast<float>(context.d[i].x());
    packet.ray.dir_y[i] = static_cast<float>(context.d[i].y());
    packet.ray.dir_z[i] = static_cast<float>(context.d[i].z());
    packet.ray.tnear[i] = 0.0f;
    packet.ray.tfar[i] = static_cast<float>(t_max);
    packet.ray.mask[i] = 0xFFFFFFFFu;
    packet.ray.time[i] = 0.0f;
    packet.ray.flags[i] = 0;
    packet.ray.id[i] = static_cast<unsigned>(i);  // the lane, for the primitives' callback
    packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect16(valid, s.scene, &context.embree, &packet);
  for (int i = 0; i < count; ++i) {
    const unsigned id = packet.hit.geomID[i];
    hits[i] = id == RTC_INVALID_GEOMETRY_ID
                  ? std::nullopt
                  : std::optional<SurfaceHit>(HitOf(s, context, i, id, packet.hit.primID[i], packet.hit.u[i],
                                                    packet.hit.v[i], packet.ray.tfar[i]));
  }
}

}  // namespace unveil
