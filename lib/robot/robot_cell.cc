#include "lib/robot/robot_cell.h"

#include "lib/common/yaml_reader.h"

namespace unveil {

RobotCell ReadRobotCell(const YamlReader& reader, const YAML::Node& root) {
  RobotCell cell;
  const YAML::Node robot = reader.Required(root, "robot", "scene");
  reader.Map(robot, "robot");
  if (robot["base"].IsDefined()) cell.model.X_WB = reader.Pose(robot["base"], "robot: base");
  if (robot["tool"].IsDefined()) {
    const YAML::Node tool = robot["tool"];
    reader.Map(tool, "robot: tool");
    reader.OnlyKeys(tool, {"radius", "length"}, "robot: tool");
    cell.bodies.tool_radius = reader.Number(tool, "radius", "robot: tool", cell.bodies.tool_radius);
    cell.bodies.tool_length = reader.Number(tool, "length", "robot: tool", cell.bodies.tool_length);
    try {
      ValidateBodyParams(cell.bodies);
    } catch (const InputError& e) {
      RethrowWithContext(e, reader.At(tool) + ": ");
    }
  }
  if (robot["safety_planes"].IsDefined()) {
    const YAML::Node planes = robot["safety_planes"];
    UNVEIL_THROW_UNLESS(planes.IsSequence(), reader.At(planes) << ": robot: safety_planes: expected a list of "
                                                                  "{point, normal}");
    for (std::size_t i = 0; i < planes.size(); ++i) {
      const std::string where = "robot: safety_planes[" + std::to_string(i) + "]";
      reader.OnlyKeys(planes[i], {"point", "normal"}, where);
      SafetyPlane plane;
      plane.point_W = reader.Vector<3>(reader.Required(planes[i], "point", where), where + ": point");
      const Eigen::Vector3d normal =
          reader.Vector<3>(reader.Required(planes[i], "normal", where), where + ": normal");
      UNVEIL_THROW_UNLESS(normal.norm() > 1e-9, reader.At(planes[i]["normal"])
                                                    << ": " << where << ": normal must not be zero, got ["
                                                    << normal.transpose() << "]");
      UNVEIL_THROW_UNLESS(plane.point_W.norm() <= 1000.0, reader.At(planes[i]["point"])
                                                              << ": " << where << ": point must be within 1 km");
      plane.normal_W = normal.normalized();
      cell.planes.push_back(plane);
    }
  }
  const YAML::Node camera = root["camera"];
  if (camera.IsDefined()) {
    reader.Map(camera, "camera");
    if (camera["mount"].IsDefined()) cell.model.X_EC = reader.Pose(camera["mount"], "camera: mount");
  }
  return cell;
}

RobotCell LoadRobotCellFile(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path, "file");
  YamlReader reader{path};
  UNVEIL_THROW_UNLESS(root.IsMap(), path << ": expected a map with a 'robot' field");
  return ReadRobotCell(reader, root);
}

}  // namespace unveil
