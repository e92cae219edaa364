#include "sim/scene_file.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <utility>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "lib/common/check.h"
#include "lib/common/yaml_reader.h"
#include "lib/loop/roi_file.h"
#include "lib/robot/robot_cell.h"
#include "sim/mesh_file.h"

namespace unveil {
namespace {

constexpr double kDeg = M_PI / 180.0;

using Reader = YamlReader;

PrimitiveShape ShapeOf(const Reader& reader, const YAML::Node& node, const std::string& where) {
  const std::string s = node.IsScalar() ? node.Scalar() : "";
  if (s == "sphere") return PrimitiveShape::kSphere;
  if (s == "box") return PrimitiveShape::kBox;
  if (s == "cylinder") return PrimitiveShape::kCylinder;
  if (s == "capsule") return PrimitiveShape::kCapsule;
  if (s == "disc") return PrimitiveShape::kDisc;
  UNVEIL_THROW_UNLESS(false, reader.At(node) << ": " << where
                                             << ": shape must be sphere, box, cylinder, capsule or disc, got '"
                                             << s << "'");
  return PrimitiveShape::kSphere;
}

// The optional `class:` of a primitive, a mesh or a material rule.
std::optional<ObjectClass> ClassField(const Reader& reader, const YAML::Node& map, const std::string& where) {
  const YAML::Node node = map["class"];
  if (!node.IsDefined()) return std::nullopt;
  const std::string name = reader.Text(node, where + ": class");
  const std::optional<ObjectClass> object_class = ParseObjectClass(name);
  UNVEIL_THROW_UNLESS(object_class, reader.At(node) << ": " << where << ": class must be "
                                                    << ListOfChoices({ObjectClassNames().begin(), ObjectClassNames().end()})
                                                    << ", got '" << name << "'");
  return object_class;
}

Primitive ReadPrimitive(const Reader& reader, const YAML::Node& node, int index) {
  std::string where = "primitives[" + std::to_string(index) + "]";
  UNVEIL_THROW_UNLESS(node.IsMap(), reader.At(node) << ": " << where << ": expected a map");
  Primitive p;
  p.name = node["name"].IsDefined() ? reader.Text(node["name"], where + ": name") : "#" + std::to_string(index);
  where += " '" + p.name + "'";
  reader.OnlyKeys(node, {"name", "shape", "position", "rpy", "radius", "half_extents", "half_length",
                         "semi_axes", "color", "ooi", "class"}, where);
  p.shape = ShapeOf(reader, reader.Required(node, "shape", where), where);
  p.X_WP = reader.Pose(node, where, /*only_pose=*/false);
  switch (p.shape) {
    case PrimitiveShape::kSphere:
      p.size = Eigen::Vector3d(reader.Number(reader.Required(node, "radius", where), where + ": radius"), 0, 0);
      break;
    case PrimitiveShape::kBox:
      p.size = reader.Vector<3>(reader.Required(node, "half_extents", where), where + ": half_extents");
      break;
    case PrimitiveShape::kCylinder:
    case PrimitiveShape::kCapsule:
      p.size = Eigen::Vector3d(reader.Number(reader.Required(node, "radius", where), where + ": radius"), 0,
                               reader.Number(reader.Required(node, "half_length", where), where + ": half_length"));
      break;
    case PrimitiveShape::kDisc: {
      const Eigen::Vector2d ab = reader.Vector<2>(reader.Required(node, "semi_axes", where), where + ": semi_axes");
      p.size = Eigen::Vector3d(ab.x(), ab.y(), 0);
      break;
    }
  }
  if (node["color"].IsDefined()) p.color_rgb = reader.Vector<3>(node["color"], where + ": color");
  if (node["ooi"].IsDefined()) {
    try {
      p.ooi = node["ooi"].as<bool>();
    } catch (const YAML::Exception&) {
      UNVEIL_THROW_UNLESS(false, reader.At(node["ooi"]) << ": " << where << ": ooi must be true or false");
    }
  }
  p.object_class = ClassField(reader, node, where);
  try {
    ValidatePrimitive(p);
  } catch (const InputError& e) {
    // "primitive 'x': field ..." -> "file:line: primitives[i] 'x': field ..."
    const std::string& message = e.message();
    RethrowWithContext(e, reader.At(node) + ": " + where + ": ", message.substr(message.find(": ") + 2));
  }
  return p;
}

bool Flag(const Reader& reader, const YAML::Node& map, const std::string& key, const std::string& where,
          bool fallback) {
  const YAML::Node node = map[key];
  if (!node.IsDefined()) return fallback;
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    UNVEIL_THROW_UNLESS(false, reader.At(node) << ": " << where << ": " << key << " must be true or false");
  }
  return fallback;
}

std::string FolderOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

// The size of `path` in bytes if it is a long step's (kLongLoadBytes or more), else 0.
std::uintmax_t LongFileBytes(const std::string& path, const LoadProgress& progress) {
  if (!progress) return 0;
  std::error_code error;
  const std::uintmax_t bytes = std::filesystem::file_size(path, error);
  return !error && bytes >= kLongLoadBytes ? bytes : 0;
}

std::string Megabytes(std::uintmax_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MB", static_cast<double>(bytes) / 1e6);
  return text;
}

std::shared_ptr<const TriangleMesh> ReadMesh(const Reader& reader, const YAML::Node& node, int index,
                                             const LoadProgress& progress) {
  std::string where = "meshes[" + std::to_string(index) + "]";
  UNVEIL_THROW_UNLESS(node.IsMap(), reader.At(node) << ": " << where << ": expected a map");
  MeshFileOptions options;
  options.name = node["name"].IsDefined() ? reader.Text(node["name"], where + ": name") : "#" + std::to_string(index);
  where += " '" + options.name + "'";
  reader.OnlyKeys(node, {"name", "file", "position", "rpy", "scale", "ooi", "class", "materials", "invert_opacity"},
                  where);
  std::string file = reader.Text(reader.Required(node, "file", where), where + ": file");
  if (!file.empty() && file[0] != '/') file = FolderOf(reader.path) + "/" + file;
  options.X_WM = reader.Pose(node, where, /*only_pose=*/false);
  options.scale = reader.Number(node, "scale", where, options.scale);
  UNVEIL_THROW_UNLESS(options.scale > 0.0, reader.At(node["scale"]) << ": " << where << ": scale must be > 0, got "
                                                                    << options.scale);
  options.ooi = Flag(reader, node, "ooi", where, options.ooi);
  options.object_class = ClassField(reader, node, where);
  options.invert_opacity = Flag(reader, node, "invert_opacity", where, options.invert_opacity);
  if (node["materials"].IsDefined()) {
    const YAML::Node rules = node["materials"];
    UNVEIL_THROW_UNLESS(rules.IsSequence(), reader.At(rules) << ": " << where << ": materials: expected a list");
    for (std::size_t r = 0; r < rules.size(); ++r) {
      const std::string rule_where = where + ": materials[" + std::to_string(r) + "]";
      reader.Map(rules[r], rule_where);
      reader.OnlyKeys(rules[r], {"match", "ooi", "class", "color"}, rule_where);
      MaterialRule rule;
      rule.pattern = reader.Text(reader.Required(rules[r], "match", rule_where), rule_where + ": match");
      if (rules[r]["ooi"].IsDefined()) rule.ooi = Flag(reader, rules[r], "ooi", rule_where, false);
      rule.object_class = ClassField(reader, rules[r], rule_where);
      if (rules[r]["color"].IsDefined()) {
        rule.color_rgb = reader.Vector<3>(rules[r]["color"], rule_where + ": color");
        UNVEIL_THROW_UNLESS((rule.color_rgb->array() >= 0.0).all() && (rule.color_rgb->array() <= 1.0).all(),
                            reader.At(rules[r]["color"]) << ": " << rule_where
                                                         << ": color components must be in [0, 1], got "
                                                         << rule.color_rgb->transpose());
      }
      options.materials.push_back(rule);
    }
  }
  try {
    const std::uintmax_t bytes = LongFileBytes(file, progress);
    if (bytes) progress(reader.path + ": " + where + ": reading " + file + " (" + Megabytes(bytes) + ")");
    auto mesh = std::make_shared<const TriangleMesh>(LoadMeshFile(file, options));
    if (bytes) progress(reader.path + ": " + where + ": " + std::to_string(mesh->triangles.size()) + " triangles");
    return mesh;
  } catch (const InputError& e) {
    // "FILE: mesh 'x': what" -> "scene.yaml:LINE: meshes[i] 'x': FILE: what"
    RethrowWithContext(e, reader.At(node) + ": " + where + ": ");
  }
}

}  // namespace

SceneDescription LoadSceneFile(const std::string& path, const LoadProgress& progress) {
  Reader reader{path};
  const std::uintmax_t bytes = LongFileBytes(path, progress);
  if (bytes) progress("reading the scene " + path + " (" + Megabytes(bytes) + ")");
  const YAML::Node root = LoadYamlFile(path, "scene file");
  UNVEIL_THROW_UNLESS(root.IsMap(), path << ": expected a map with roi, robot, camera and primitives");
  reader.OnlyKeys(root, {"roi", "robot", "camera", "primitives", "meshes"}, "scene");
  SceneDescription scene;
  scene.path = path;

  const RoiDescription roi = ReadRoi(reader, root);
  scene.roi_center_W = roi.center_W;
  scene.roi_radius = roi.radius;

  const YAML::Node robot = reader.Required(root, "robot", "scene");
  reader.OnlyKeys(robot, {"base", "start_joints", "tool", "safety_planes"}, "robot");
  const RobotCell cell = ReadRobotCell(reader, root);  // the base, the tool, the camera's mount
  scene.X_WB = cell.model.X_WB;
  scene.X_EC = cell.model.X_EC;
  scene.bodies = cell.bodies;
  scene.safety_planes = cell.planes;
  const Eigen::Matrix<double, 6, 1> q_deg =
      reader.Vector<6>(reader.Required(robot, "start_joints", "robot"), "robot: start_joints");
  scene.start_joints = q_deg * kDeg;
  const Ur5eModel limits;
  for (int i = 0; i < 6; ++i) {
    UNVEIL_THROW_UNLESS(scene.start_joints[i] >= limits.q_min[i] && scene.start_joints[i] <= limits.q_max[i],
                        reader.At(robot["start_joints"]) << ": robot: start_joints: joint " << i + 1
                                                         << " is outside its limits, got " << q_deg[i] << " deg");
  }

  const YAML::Node camera = reader.Required(root, "camera", "scene");
  reader.OnlyKeys(camera, {"mount", "width", "height", "fx", "fy", "cx", "cy", "stride", "depth_noise",
                           "color_noise", "seed", "min_depth", "max_depth", "engine"}, "camera");
  RaycastCameraParams& c = scene.camera;
  c.width = reader.Integer(camera, "width", "camera", c.width, 1, 8192);
  c.height = reader.Integer(camera, "height", "camera", c.height, 1, 8192);
  c.intrinsics.fx = reader.Number(camera, "fx", "camera", c.intrinsics.fx);
  c.intrinsics.fy = reader.Number(camera, "fy", "camera", c.intrinsics.fy);
  c.intrinsics.cx = reader.Number(camera, "cx", "camera", c.intrinsics.cx);
  c.intrinsics.cy = reader.Number(camera, "cy", "camera", c.intrinsics.cy);
  c.stride = reader.Integer(camera, "stride", "camera", c.stride, 1, 64);
  c.depth_noise = reader.Number(camera, "depth_noise", "camera", c.depth_noise);
  c.color_noise = reader.Number(camera, "color_noise", "camera", c.color_noise);
  c.seed = static_cast<unsigned>(reader.Integer(camera, "seed", "camera", static_cast<int>(c.seed), 0,
                                                std::numeric_limits<int>::max()));
  c.min_depth = reader.Number(camera, "min_depth", "camera", c.min_depth);
  c.max_depth = reader.Number(camera, "max_depth", "camera", c.max_depth);
  if (camera["engine"].IsDefined()) {
    const YAML::Node engine = camera["engine"];
    const auto parsed = ParseRayEngine(engine.IsScalar() ? engine.Scalar() : "");
    UNVEIL_THROW_UNLESS(parsed, reader.At(engine) << ": camera: engine must be " << RayEngineChoices() << ", got '"
                                                  << (engine.IsScalar() ? engine.Scalar() : "") << "'");
    c.engine = *parsed;
  } else if (root["meshes"].IsDefined()) {
    c.engine = RayEngine::kEmbree;
  }
  try {
    c.Validate();
  } catch (const InputError& e) {
    RethrowWithContext(e, reader.At(camera) + ": ");
  }

  const YAML::Node primitives = root["primitives"], meshes = root["meshes"];
  UNVEIL_THROW_UNLESS(primitives.IsDefined() || meshes.IsDefined(),
                      path << ": scene: missing field 'primitives' (or 'meshes')");
  for (const auto& [list, key] : {std::pair{primitives, "primitives"}, std::pair{meshes, "meshes"}}) {
    UNVEIL_THROW_UNLESS(!list.IsDefined() || (list.IsSequence() && list.size() > 0),
                        reader.At(list) << ": " << key << ": expected a non-empty list");
  }
  for (std::size_t i = 0; primitives.IsDefined() && i < primitives.size(); ++i) {
    scene.geometry.primitives.push_back(ReadPrimitive(reader, primitives[i], static_cast<int>(i)));
  }
  if (bytes) progress(path + ": " + std::to_string(scene.geometry.primitives.size()) + " primitives");
  for (std::size_t i = 0; meshes.IsDefined() && i < meshes.size(); ++i) {
    scene.geometry.meshes.push_back(ReadMesh(reader, meshes[i], static_cast<int>(i), progress));
  }
  UNVEIL_THROW_UNLESS(scene.geometry.any_ooi() || meshes.IsDefined(),
                      reader.At(primitives) << ": primitives: none is marked ooi: true");
  UNVEIL_THROW_UNLESS(scene.geometry.any_ooi(), reader.At(meshes) << ": scene: nothing is the OOI: mark a primitive "
                                                                     "ooi: true, or a mesh or some of its materials");
  try {
    RaycastCamera::CheckEngine(scene.geometry, c);
  } catch (const InputError& e) {
    RethrowWithContext(e, reader.At(camera) + ": ");
  }
  return scene;
}

LoadProgress StderrProgress(const std::string& program) {
  return [program](const std::string& line) { std::fprintf(stderr, "%s: %s\n", program.c_str(), line.c_str()); };
}

Ur5eModel RobotOf(const SceneDescription& scene) {
  Ur5eModel model;
  model.X_WB = scene.X_WB;
  model.X_EC = scene.X_EC;
  return model;
}

}  // namespace unveil
