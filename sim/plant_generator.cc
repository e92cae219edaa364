#include "sim/plant_generator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "lib/common/check.h"
#include "sim/sphere_scenes.h"

namespace unveil {

std::optional<PlantSpecies> ParsePlantSpecies(const std::string& name) {
  if (name == "capsicum") return PlantSpecies::kCapsicum;
  if (name == "vine") return PlantSpecies::kVine;
  return std::nullopt;
}

const char* PlantSpeciesName(PlantSpecies species) {
  return species == PlantSpecies::kVine ? "vine" : "capsicum";
}

void PlantParams::Validate() const {
  UNVEIL_THROW_UNLESS(leaf_grid >= 1 && leaf_grid <= 64, "plant: leaf_grid must be in [1, 64], got " << leaf_grid);
  UNVEIL_THROW_UNLESS(tube_sides >= 3 && tube_sides <= 64, "plant: tube_sides must be in [3, 64], got " << tube_sides);
}

namespace {

using Eigen::Vector3d;
constexpr double kPi = M_PI;

// A unit vector perpendicular to `v`.
Vector3d Perpendicular(const Vector3d& v) {
  const Vector3d n = v.normalized();
  const Vector3d other = std::abs(n.z()) < 0.9 ? Vector3d::UnitZ() : Vector3d::UnitX();
  return n.cross(other).normalized();
}

// `v` turned by `angle` about `axis`.
Vector3d Turned(const Vector3d& v, const Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()) * v;
}

// --- Textures the generator draws --------------------------------------

std::shared_ptr<Texture> DrawTexture(int width, int height, const std::function<Eigen::Vector4d(double, double)>& at) {
  auto t = std::make_shared<Texture>();
  t->width = width;
  t->height = height;
  t->rgba.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      // The texel's centre in texture coordinates (v up).
      const double u = (col + 0.5) / width, v = 1.0 - (row + 0.5) / height;
      const Eigen::Vector4d c = at(u, v);
      for (int k = 0; k < 4; ++k) {
        t->rgba[(static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)) * 4 +
                static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(c[k], 0.0, 1.0)));
      }
    }
  }
  t->has_alpha = true;
  return t;
}

// Veins: the midrib along u = 1/2, and lateral veins rising from it.
double Veins(double s, double t, double spacing) {
  const double midrib = std::exp(-std::pow(s / 0.015, 2));
  const double phase = (t - 1.2 * std::abs(s)) / spacing;
  const double lateral = std::exp(-std::pow((phase - std::round(phase)) * spacing / 0.012, 2)) * (std::abs(s) > 0.02);
  return std::max(midrib, 0.6 * lateral);
}

// An ovate pepper leaf: (u, v) = (across, base → tip).
std::shared_ptr<Texture> CapsicumLeafTexture() {
  return DrawTexture(64, 128, [](double u, double v) {
    const double s = u - 0.5;
    const double half_width = 0.48 * std::pow(std::sin(kPi * std::pow(v, 0.8)), 0.9);
    const double vein = Veins(s, v, 0.14);
    const Eigen::Vector3d green(0.16, 0.42, 0.10), light(0.40, 0.62, 0.28);
    const Eigen::Vector3d rgb = (1.0 - vein) * green * (0.9 + 0.2 * v) + vein * light;
    return Eigen::Vector4d(rgb.x(), rgb.y(), rgb.z(), std::abs(s) <= half_width ? 1.0 : 0.0);
  });
}

// A palmate vine leaf, five toothed lobes about a point near its base.
std::shared_ptr<Texture> VineLeafTexture() {
  return DrawTexture(128, 128, [](double u, double v) {
    const Eigen::Vector2d p(u - 0.5, v - 0.38);
    const double r = p.norm(), phi = std::atan2(p.x(), p.y());  // 0 toward the tip
    double reach = 0.46 * (0.68 + 0.32 * std::pow(std::abs(std::cos(2.5 * phi)), 0.6)) + 0.012 * std::cos(36.0 * phi);
    if (std::abs(phi) > 0.8 * kPi) reach *= std::max(0.15, 1.0 - (std::abs(phi) - 0.8 * kPi) / (0.2 * kPi));  // the sinus
    const double vein = std::exp(-std::pow(std::fmod(phi + 2.0 * kPi + 0.2 * kPi, 0.4 * kPi) - 0.2 * kPi, 2) /
                                 std::pow(0.012 / std::max(r, 0.02), 2));
    const Eigen::Vector3d green(0.20, 0.45, 0.12), light(0.45, 0.65, 0.30);
    const Eigen::Vector3d rgb = (1.0 - 0.7 * vein) * green * (0.85 + 0.3 * r) + 0.7 * vein * light;
    return Eigen::Vector4d(rgb.x(), rgb.y(), rgb.z(), r <= reach ? 1.0 : 0.0);
  });
}

// --- The mesh builder --------------------------------------------------

class MeshBuilder {
 public:
  MeshBuilder(TriangleMesh* mesh, const PlantParams& params) : mesh_(mesh), params_(params) {}

  std::uint32_t AddMaterial(const std::string& name, ObjectClass object_class, const Eigen::Vector3d& rgb,
                            std::shared_ptr<const Texture> texture = nullptr) {
    MeshMaterial m;
    m.name = name;
    m.object_class = object_class;
    m.color_rgb = rgb;
    m.diffuse = std::move(texture);
    if (m.diffuse) m.opacity_source = OpacitySource::kDiffuseAlpha;
    mesh_->materials.push_back(m);
    return static_cast<std::uint32_t>(mesh_->materials.size() - 1);
  }

  // A closed tube along `path` (at least 2 points), radius r[i] at path[i].
  void Tube(const std::vector<Vector3d>& path, const std::vector<double>& r, std::uint32_t material) {
    const int sides = params_.tube_sides;
    const auto first = Vertices();
    Vector3d normal = Perpendicular(path[1] - path[0]);
    for (std::size_t i = 0; i < path.size(); ++i) {
      const Vector3d tangent = (i + 1 < path.size() ? path[i + 1] - path[i] : path[i] - path[i - 1]).normalized();
      normal = (normal - normal.dot(tangent) * tangent).normalized();  // parallel transport
      const Vector3d binormal = tangent.cross(normal);
      for (int k = 0; k < sides; ++k) {
        const double a = 2.0 * kPi * k / sides;
        Vertex(path[i] + r[i] * (std::cos(a) * normal + std::sin(a) * binormal),
               {static_cast<float>(k) / static_cast<float>(sides), static_cast<float>(i) / static_cast<float>(path.size())});
      }
    }
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      for (int k = 0; k < sides; ++k) {
        const auto a = first + static_cast<std::uint32_t>(i * sides + k);
        const auto b = first + static_cast<std::uint32_t>(i * sides + (k + 1) % sides);
        Quad(a, b, b + sides, a + sides, material);
      }
    }
    for (const std::size_t end : {std::size_t{0}, path.size() - 1}) {  // the caps, as fans
      const auto centre = Vertices();
      Vertex(path[end], {0.0f, 0.0f});
      for (int k = 0; k < sides; ++k) {
        const auto a = first + static_cast<std::uint32_t>(end * sides + k);
        const auto b = first + static_cast<std::uint32_t>(end * sides + (k + 1) % sides);
        Triangle(centre, a, b, material);
      }
    }
  }

  // A leaf blade from `base` along `axis`, its face toward `normal`: a grid
  // bent along its length and cupped across, texture (across, along).
  void Leaf(const Vector3d& base, const Vector3d& axis, const Vector3d& normal, double length, double width,
            double bend, double cup, std::uint32_t material) {
    const int nu = params_.leaf_grid, nv = 2 * params_.leaf_grid;
    const Vector3d along = axis.normalized();
    const Vector3d up = (normal - normal.dot(along) * along).normalized();
    const Vector3d side = along.cross(up);
    const auto first = Vertices();
    for (int j = 0; j <= nv; ++j) {
      for (int i = 0; i <= nu; ++i) {
        const double u = static_cast<double>(i) / nu, v = static_cast<double>(j) / nv, s = u - 0.5;
        const Vector3d p = base + v * length * along + s * width * side +
                           (bend * length * v * v + cup * width * 4.0 * s * s) * up;
        Vertex(p, {static_cast<float>(u), static_cast<float>(v)});
      }
    }
    for (int j = 0; j < nv; ++j) {
      for (int i = 0; i < nu; ++i) {
        const auto a = first + static_cast<std::uint32_t>(j * (nu + 1) + i);
        Quad(a, a + 1, a + 1 + static_cast<std::uint32_t>(nu + 1), a + static_cast<std::uint32_t>(nu + 1), material);
      }
    }
  }

  // A closed body of revolution about `axis` from `top`: radius profile
  // rho(t) for t ∈ [0, 1] along `height`, modulated by lobes around.
  void Body(const Vector3d& top, const Vector3d& axis, double height, const std::function<double(double)>& rho,
            int lobes, double lobe_depth, int rings, int segments, std::uint32_t material) {
    const Vector3d a = axis.normalized(), n = Perpendicular(a), b = a.cross(n);
    const auto first = Vertices();
    for (int j = 0; j <= rings; ++j) {
      const double t = static_cast<double>(j) / rings;
      for (int k = 0; k < segments; ++k) {
        const double phi = 2.0 * kPi * k / segments;
        const double r = rho(t) * (1.0 + lobe_depth * std::cos(lobes * phi));
        Vertex(top + t * height * a + r * (std::cos(phi) * n + std::sin(phi) * b),
               {static_cast<float>(k) / static_cast<float>(segments), static_cast<float>(t)});
      }
    }
    for (int j = 0; j < rings; ++j) {
      for (int k = 0; k < segments; ++k) {
        const auto p = first + static_cast<std::uint32_t>(j * segments + k);
        const auto q = first + static_cast<std::uint32_t>(j * segments + (k + 1) % segments);
        Quad(p, q, q + static_cast<std::uint32_t>(segments), p + static_cast<std::uint32_t>(segments), material);
      }
    }
  }

  std::uint32_t Vertices() const { return static_cast<std::uint32_t>(mesh_->vertices_W.size()); }
  std::size_t Triangles() const { return mesh_->triangles.size(); }

 private:
  void Vertex(const Vector3d& p, const Eigen::Vector2f& uv) {
    mesh_->vertices_W.push_back(p.cast<float>());
    mesh_->uv.push_back(uv);
  }
  void Triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t material) {
    mesh_->triangles.push_back({a, b, c});
    mesh_->material.push_back(material);
  }
  void Quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d, std::uint32_t material) {
    Triangle(a, b, c, material);
    Triangle(a, c, d, material);
  }
  TriangleMesh* mesh_;
  const PlantParams& params_;
};

// A vector of coordinates U(lo, hi) each, drawn x, then y, then z (the
// order of a call's arguments is the compiler's: one draw per statement).
Vector3d Draw(SceneRandom* random, std::pair<double, double> x, std::pair<double, double> y,
              std::pair<double, double> z) {
  Vector3d v;
  v.x() = random->Uniform(x.first, x.second);
  v.y() = random->Uniform(y.first, y.second);
  v.z() = random->Uniform(z.first, z.second);
  return v;
}

// A gently curving path of `n` + 1 points from `start` along `dir`, bending
// toward `toward` by `bend` (rad over its length).
std::vector<Vector3d> Curve(const Vector3d& start, const Vector3d& dir, double length, const Vector3d& toward,
                            double bend, int n) {
  std::vector<Vector3d> path{start};
  Vector3d d = dir.normalized();
  const Vector3d axis = d.cross(toward).norm() > 1e-9 ? d.cross(toward).normalized() : Perpendicular(d);
  for (int i = 0; i < n; ++i) {
    path.push_back(path.back() + length / n * d);
    d = Turned(d, axis, bend / n);
  }
  return path;
}

std::vector<double> Taper(double r0, double r1, std::size_t n) {
  std::vector<double> r;
  for (std::size_t i = 0; i < n; ++i) r.push_back(r0 + (r1 - r0) * static_cast<double>(i) / static_cast<double>(n - 1));
  return r;
}

// The triangles [first, last) of one fruit or stalk, and its centre.
struct Part {
  std::size_t first, last;
  Vector3d centre;
};

// --- Capsicum ----------------------------------------------------------

struct CapsicumBuilder {
  MeshBuilder& mesh;
  SceneRandom& random;
  const PlantParams& params;
  std::uint32_t bark, leaf, fruit, peduncle;
  std::vector<Part> fruits;
  int leaves{0};
  double leaf_azimuth{0.0};

  void LeafAt(const Vector3d& node, const Vector3d& branch_dir) {
    leaf_azimuth += 137.5 * kPi / 180.0;  // the golden angle, as phyllotaxis
    const Vector3d side = Turned(Perpendicular(branch_dir), branch_dir, leaf_azimuth);
    const Vector3d out = (side + random.Uniform(0.2, 0.7) * Vector3d::UnitZ()).normalized();
    const double petiole = random.Uniform(0.025, 0.045);
    const auto path = Curve(node, out, petiole, -Vector3d::UnitZ(), 0.3, 3);
    mesh.Tube(path, Taper(0.0022, 0.0015, path.size()), peduncle);
    const Vector3d axis = (path.back() - path[path.size() - 2]).normalized();
    const Vector3d normal = Turned(Vector3d::UnitZ(), axis, random.Uniform(-0.5, 0.5));
    const double length = random.Uniform(0.07, 0.12);
    const double bend = random.Uniform(-0.5, -0.15);
    const double cup = random.Uniform(0.05, 0.2);
    mesh.Leaf(path.back(), axis, normal, length, 0.5 * length, bend, cup, leaf);
    ++leaves;
  }

  void FruitAt(const Vector3d& node) {
    const double azimuth = random.Uniform(0, 2 * kPi);
    const double lateral = random.Uniform(-1, 1);
    const Vector3d out = (Perpendicular(Vector3d::UnitZ()) * std::cos(azimuth) + Vector3d::UnitY() * lateral).normalized();
    const auto stalk = Curve(node, (out - 0.4 * Vector3d::UnitZ()).normalized(), random.Uniform(0.03, 0.045),
                             -Vector3d::UnitZ(), 1.2, 4);
    mesh.Tube(stalk, Taper(0.004, 0.003, stalk.size()), peduncle);
    const double height = random.Uniform(0.07, 0.10), width = random.Uniform(0.026, 0.034);
    const Vector3d axis = (-Vector3d::UnitZ() + 0.25 * (stalk.back() - stalk.front()).normalized()).normalized();
    const int rings = 3 * params.leaf_grid, segments = 4 * params.leaf_grid;
    const std::size_t first = mesh.Triangles();
    // A blocky pepper: broad shoulders, a blunt lobed tip.
    mesh.Body(stalk.back() - 0.004 * axis, axis, height,
              [&](double t) { return width * std::pow(std::sin(kPi * std::min(1.0, 0.15 + 0.95 * t)), 0.45) *
                                     (1.0 - 0.25 * t); },
              4, 0.06, rings, segments, fruit);
    fruits.push_back({first, mesh.Triangles(), stalk.back() + 0.5 * height * axis});
  }

  void Branch(const Vector3d& start, const Vector3d& dir, double length, double radius, int depth) {
    const int nodes = 3;
    const auto path = Curve(start, dir, length, Vector3d::UnitZ(), random.Uniform(0.1, 0.4), nodes * 2);
    mesh.Tube(path, Taper(radius, 0.75 * radius, path.size()), bark);
    for (int i = 2; i < static_cast<int>(path.size()); i += 2) {
      LeafAt(path[static_cast<std::size_t>(i)], path[static_cast<std::size_t>(i)] - path[static_cast<std::size_t>(i - 1)]);
      if (random.Uniform(0, 1) < 0.5) LeafAt(path[static_cast<std::size_t>(i)], dir);
    }
    const Vector3d end = path.back(), end_dir = (path.back() - path[path.size() - 2]).normalized();
    if (depth == 0) return;
    if (random.Uniform(0, 1) < 0.75) FruitAt(end);
    const int forks = random.Uniform(0, 1) < 0.7 ? 2 : 3;
    const double spin = random.Uniform(0, 2 * kPi);
    for (int f = 0; f < forks; ++f) {
      const Vector3d away = Turned(Perpendicular(end_dir), end_dir, spin + 2 * kPi * f / forks);
      const Vector3d d = Turned(end_dir, end_dir.cross(away), random.Uniform(0.4, 0.7));
      Branch(end, d, length * random.Uniform(0.75, 0.95), 0.75 * radius, depth - 1);
    }
  }
};

// --- Vine --------------------------------------------------------------

struct VineBuilder {
  MeshBuilder& mesh;
  SceneRandom& random;
  const PlantParams& params;
  std::uint32_t cane, wire, leaf, berry, stalk, stalk_red, petiole;
  std::vector<Part> stalks;
  int leaves{0}, clusters{0};

  void LeafFrom(const Vector3d& node, const Vector3d& out) {
    const auto path = Curve(node, out, random.Uniform(0.06, 0.1), -Vector3d::UnitZ(), 0.6, 3);
    mesh.Tube(path, Taper(0.0025, 0.0018, path.size()), petiole);
    const Vector3d axis = (path.back() - path[path.size() - 2]).normalized();
    // Hanging, its face toward the side the petiole leaves on.
    const Vector3d blade = (Vector3d::UnitZ() * random.Uniform(-0.2, 0.6) + 0.5 * axis).normalized();
    const Vector3d normal = Vector3d(out.x(), out.y(), 0.0).normalized() + Vector3d(0, 0, random.Uniform(-0.3, 0.3));
    const double length = random.Uniform(0.12, 0.18);
    const double bend = random.Uniform(-0.15, 0.15);
    const double cup = random.Uniform(0.0, 0.12);
    mesh.Leaf(path.back() - 0.1 * length * blade, blade, normal, length, length, bend, cup, leaf);
    ++leaves;
  }

  void Cluster(const Vector3d& top, bool target) {
    // The stalk: the paper's red tube on the target (8 mm across, 4 cm), a green one elsewhere.
    const std::size_t first = mesh.Triangles();
    const Vector3d stalk_end = top - Vector3d(0, 0, 0.04);
    mesh.Tube({top, top - Vector3d(0, 0, 0.02), stalk_end}, {0.004, 0.004, 0.004}, target ? stalk_red : stalk);
    stalks.push_back({first, mesh.Triangles(), top - Vector3d(0, 0, 0.02)});
    const double length = random.Uniform(0.10, 0.15);
    const auto rachis = Curve(stalk_end, -Vector3d::UnitZ(), length, Vector3d::UnitX(), random.Uniform(-0.3, 0.3), 4);
    mesh.Tube(rachis, Taper(0.0025, 0.0015, rachis.size()), stalk);
    const int rings = std::max(2, params.leaf_grid / 2 + 1), segments = std::max(4, params.leaf_grid + 2);
    for (double t = 0.05; t <= 1.0; t += 0.09) {
      const Vector3d c = stalk_end - Vector3d(0, 0, t * length);
      const double spread = 0.045 * (1.0 - 0.75 * t);
      const int around = std::max(3, static_cast<int>(std::lround(14.0 * (1.0 - 0.7 * t))));
      const double spin = random.Uniform(0, 2 * kPi);
      for (int k = 0; k < around; ++k) {
        const double a = spin + 2 * kPi * k / around;
        const double r = random.Uniform(0.007, 0.009);
        const Vector3d p = c + spread * random.Uniform(0.6, 1.0) * Vector3d(std::cos(a), std::sin(a), 0.0);
        mesh.Body(p + Vector3d(0, 0, r), -Vector3d::UnitZ(), 2.0 * r,
                  [r](double s) { return r * std::sqrt(std::max(0.0, 1.0 - (2 * s - 1) * (2 * s - 1))); }, 0, 0.0,
                  rings, segments, berry);
      }
    }
    ++clusters;
  }
};

void Centre(const Vector3d& c, TriangleMesh* mesh) {
  for (auto& v : mesh->vertices_W) v = (v.cast<double>() - c).cast<float>();
}

// The farthest OOI vertex from the origin.
double OoiRadius(const TriangleMesh& mesh) {
  double r = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!mesh.materials[mesh.material[t]].ooi) continue;
    for (const std::uint32_t k : mesh.triangles[t]) r = std::max(r, static_cast<double>(mesh.vertices_W[k].norm()));
  }
  return r;
}

GeneratedPlant MakeCapsicum(const PlantParams& params, SceneRandom& random) {
  GeneratedPlant plant;
  MeshBuilder mesh(&plant.mesh, params);
  CapsicumBuilder b{mesh, random, params, 0, 0, 0, 0, {}, 0, 0.0};
  b.bark = mesh.AddMaterial("bark", ObjectClass::kRigid, {0.30, 0.40, 0.18});
  b.leaf = mesh.AddMaterial("leaf", ObjectClass::kLeaf, {0.16, 0.42, 0.10}, CapsicumLeafTexture());
  b.fruit = mesh.AddMaterial("frt_green", ObjectClass::kFruit, {0.20, 0.50, 0.12});
  b.peduncle = mesh.AddMaterial("peduncle", ObjectClass::kRigid, {0.25, 0.45, 0.15});
  const std::uint32_t ripe = mesh.AddMaterial("frt_red", ObjectClass::kFruit, {0.78, 0.06, 0.04});
  plant.mesh.materials[ripe].ooi = true;
  const double h0 = random.Uniform(0.16, 0.22);
  const Vector3d lean = Draw(&random, {-0.1, 0.1}, {-0.1, 0.1}, {1.0, 1.0});
  const double stem_bend = random.Uniform(-0.1, 0.1);
  const auto stem = Curve(Vector3d::Zero(), lean, h0, Vector3d::UnitX(), stem_bend, 4);
  mesh.Tube(stem, Taper(0.008, 0.007, stem.size()), b.bark);
  b.LeafAt(stem[2], stem[2] - stem[1]);
  const int forks = 3;
  for (int f = 0; f < forks; ++f) {
    const Vector3d away = Turned(Vector3d::UnitX(), Vector3d::UnitZ(), 2 * kPi * f / forks + random.Uniform(-0.3, 0.3));
    const double tilt = random.Uniform(0.35, 0.6);
    const double length = random.Uniform(0.11, 0.15);
    b.Branch(stem.back(), Turned(Vector3d::UnitZ(), Vector3d::UnitZ().cross(away), tilt), length, 0.0065, 3);
  }
  if (b.fruits.empty()) b.FruitAt(stem.back());
  // The ripe fruit: one of those not at the plant's top (the camera looks at it from the side).
  std::vector<std::size_t> order(b.fruits.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return b.fruits[x].centre.z() < b.fruits[y].centre.z();
  });
  const std::size_t lower_half = std::max<std::size_t>(1, (order.size() + 1) / 2);
  const Part& target = b.fruits[order[std::min(order.size() - 1, static_cast<std::size_t>(random.Uniform(0, 1) * lower_half))]];
  for (std::size_t t = target.first; t < target.last; ++t) plant.mesh.material[t] = ripe;
  Centre(target.centre, &plant.mesh);
  plant.ooi_radius = OoiRadius(plant.mesh);
  plant.leaves = b.leaves;
  plant.fruits = static_cast<int>(b.fruits.size());
  return plant;
}

GeneratedPlant MakeVine(const PlantParams& params, SceneRandom& random) {
  GeneratedPlant plant;
  MeshBuilder mesh(&plant.mesh, params);
  VineBuilder b{mesh, random, params, 0, 0, 0, 0, 0, 0, 0, {}, 0, 0};
  b.cane = mesh.AddMaterial("cane", ObjectClass::kRigid, {0.45, 0.30, 0.15});
  b.wire = mesh.AddMaterial("wire", ObjectClass::kRigid, {0.60, 0.60, 0.62});
  b.leaf = mesh.AddMaterial("leaf", ObjectClass::kLeaf, {0.20, 0.45, 0.12}, VineLeafTexture());
  b.berry = mesh.AddMaterial("berry", ObjectClass::kFruit, {0.30, 0.10, 0.38});
  b.stalk = mesh.AddMaterial("stalk", ObjectClass::kRigid, {0.35, 0.45, 0.20});
  b.stalk_red = mesh.AddMaterial("stalk_red", ObjectClass::kRigid, {0.80, 0.06, 0.05});
  b.petiole = mesh.AddMaterial("petiole", ObjectClass::kRigid, {0.30, 0.50, 0.18});
  plant.mesh.materials[b.stalk_red].ooi = true;
  // The cane along y at 0.45 m, the wire above it.
  std::vector<Vector3d> cane;
  for (int i = 0; i <= 20; ++i) {
    const double y = -0.5 + i * 0.05;
    cane.emplace_back(0.01 * std::sin(7.0 * y + random.Uniform(0, 0.5)), y, 0.45 + 0.008 * std::sin(11.0 * y));
  }
  mesh.Tube(cane, std::vector<double>(cane.size(), 0.012), b.cane);
  mesh.Tube({Vector3d(0.03, -0.6, 0.53), Vector3d(0.03, 0.6, 0.53)}, {0.0015, 0.0015}, b.wire);
  // Shoots every 10-14 cm, each with leaves; clusters below every other node.
  const int target_shoot = 3 + static_cast<int>(random.Uniform(0, 2));
  int shoot = 0;
  for (double y = -0.42; y < 0.42; y += random.Uniform(0.10, 0.14), ++shoot) {
    const Vector3d node(0.0, y, 0.455);
    const double side = shoot % 2 == 0 ? -1.0 : 1.0;
    const Vector3d shoot_dir = Draw(&random, {0.3 * side, 0.3 * side}, {-0.2, 0.2}, {1.0, 1.0});
    const double shoot_length = random.Uniform(0.18, 0.3);
    const double shoot_bend = random.Uniform(0.2, 0.6);
    const auto path = Curve(node, shoot_dir, shoot_length, Vector3d(side, 0, 0), shoot_bend, 6);
    mesh.Tube(path, Taper(0.006, 0.004, path.size()), b.cane);
    for (int k = 2; k < static_cast<int>(path.size()); k += 2) {
      const double out = k % 4 == 0 ? side : -side;
      b.LeafFrom(path[static_cast<std::size_t>(k)], Draw(&random, {out, out}, {-0.5, 0.5}, {-0.6, 0.2}));
    }
    if (shoot % 2 == 1 || shoot == target_shoot) {
      b.Cluster(node + Vector3d(random.Uniform(-0.02, 0.02), 0.02, -0.012), shoot == target_shoot);
      // Leaves hanging around the cluster, on both sides: what hides it.
      b.LeafFrom(node + Vector3d(0, -0.03, 0), Draw(&random, {-1.0, -1.0}, {-0.6, 0.6}, {-0.9, -0.4}));
      if (random.Uniform(0, 1) < 0.6) {
        b.LeafFrom(node + Vector3d(0, 0.03, 0), Draw(&random, {1.0, 1.0}, {-0.6, 0.6}, {-0.9, -0.4}));
      }
    }
  }
  const Part* target = nullptr;
  for (const Part& p : b.stalks) {
    if (plant.mesh.material[p.first] == b.stalk_red) target = &p;
  }
  UNVEIL_THROW_UNLESS(target != nullptr, "plant vine: no target cluster (seed " << params.seed << ")");
  Centre(target->centre, &plant.mesh);
  plant.ooi_radius = OoiRadius(plant.mesh);
  plant.leaves = b.leaves;
  plant.fruits = b.clusters;
  return plant;
}

void WriteOrThrow(std::ofstream& out, const std::string& path) {
  UNVEIL_THROW_UNLESS(out.good(), path << ": cannot write the file");
}

}  // namespace

GeneratedPlant GeneratePlant(const PlantParams& params) {
  params.Validate();
  SceneRandom random(params.seed * 0x9E3779B97F4A7C15ULL + (params.species == PlantSpecies::kVine ? 2 : 1));
  GeneratedPlant plant = params.species == PlantSpecies::kVine ? MakeVine(params, random) : MakeCapsicum(params, random);
  plant.mesh.name = std::string(PlantSpeciesName(params.species)) + "_" + std::to_string(params.seed);
  ValidateMesh(plant.mesh);
  return plant;
}

void SavePlantObj(const TriangleMesh& mesh, const std::string& dir, const std::string& stem) {
  ValidateMesh(mesh);
  const std::string obj_path = dir + "/" + stem + ".obj", mtl_path = dir + "/" + stem + ".mtl";
  std::ofstream mtl(mtl_path);
  WriteOrThrow(mtl, mtl_path);
  mtl << "# unveil's procedural plant '" << mesh.name << "' (sim/plant_generator.h)\n";
  for (const MeshMaterial& m : mesh.materials) {
    char kd[96];
    std::snprintf(kd, sizeof(kd), "Kd %.4f %.4f %.4f", m.color_rgb.x(), m.color_rgb.y(), m.color_rgb.z());
    mtl << "newmtl " << m.name << "\n" << kd << "\n";
    if (m.diffuse) {
      const std::string png = stem + "_" + m.name + ".png";
      SaveTexture(*m.diffuse, dir + "/" + png);
      // The texture's alpha is the cut: map_d names it too, for other viewers.
      mtl << "map_Kd " << png << "\nmap_d " << png << "\n";
    }
  }
  WriteOrThrow(mtl, mtl_path);
  std::ofstream obj(obj_path);
  WriteOrThrow(obj, obj_path);
  obj << "# unveil's procedural plant '" << mesh.name << "': " << mesh.triangles.size() << " triangles\n"
      << "mtllib " << stem << ".mtl\n";
  char line[128];
  for (const Eigen::Vector3f& v : mesh.vertices_W) {
    std::snprintf(line, sizeof(line), "v %.6f %.6f %.6f\n", v.x(), v.y(), v.z());
    obj << line;
  }
  for (const Eigen::Vector2f& uv : mesh.uv) {
    std::snprintf(line, sizeof(line), "vt %.5f %.5f\n", uv.x(), uv.y());
    obj << line;
  }
  const bool uv = !mesh.uv.empty();
  for (std::size_t m = 0; m < mesh.materials.size(); ++m) {
    bool named = false;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      if (mesh.material[t] != m) continue;
      if (!named) obj << "usemtl " << mesh.materials[m].name << "\n";
      named = true;
      const auto& f = mesh.triangles[t];
      if (uv) {
        std::snprintf(line, sizeof(line), "f %u/%u %u/%u %u/%u\n", f[0] + 1, f[0] + 1, f[1] + 1, f[1] + 1, f[2] + 1,
                      f[2] + 1);
      } else {
        std::snprintf(line, sizeof(line), "f %u %u %u\n", f[0] + 1, f[1] + 1, f[2] + 1);
      }
      obj << line;
    }
  }
  WriteOrThrow(obj, obj_path);
}

}  // namespace unveil
