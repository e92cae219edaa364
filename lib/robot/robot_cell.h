#pragma once
/// @file
/// The arm of a cell as its scene (or experiment) file gives it, apart from
/// the scene's geometry: the UR5e's base in the world, the camera on its
/// flange and the tool, what the safety filter needs to know of the robot
/// (lib/safety/safety_filter.h). No simulator is linked to read it:
///   robot: {base: {position: [x, y, z], rpy: [r, p, y]},   # m, degrees
///           tool: {radius: 0.02, length: 0.06},         # m; length 0: none
///           safety_planes: [{point: [0, 0, 0], normal: [0, 0, 1]}]}
///                                # m, world: the arm keeps to the normal's side
///   camera: {mount: {position: [...], rpy: [...]}}      # the camera in the flange frame
/// Other fields of these maps (a scene's start joints, its camera's
/// intrinsics) and other top-level keys are the caller's.

#include <string>
#include <vector>

#include "lib/robot/ur5e.h"
#include "lib/robot/ur5e_bodies.h"

namespace YAML {
class Node;
}

namespace unveil {

struct YamlReader;

struct RobotCell {
  Ur5eModel model;        ///< UR's arm with the cell's base (X_WB) and camera mount (X_EC)
  Ur5eBodyParams bodies;  ///< the parts on its flange
  /// The cell's known surfaces (a table's top, a wall), which the safety
  /// filter keeps the arm clear of beside its map; none unless listed.
  std::vector<SafetyPlane> planes;
};

/// The `robot` (required) and `camera` (optional) maps of `root`;
/// InputError "FILE:LINE: robot: tool: ..." for a bad field.
RobotCell ReadRobotCell(const YamlReader& reader, const YAML::Node& root);
/// The cell of the YAML file `path` (a scene or experiment file).
RobotCell LoadRobotCellFile(const std::string& path);

}  // namespace unveil
