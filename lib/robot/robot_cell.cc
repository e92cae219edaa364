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
