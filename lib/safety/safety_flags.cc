#include "lib/safety/safety_flags.h"

#include "lib/common/check.h"
#include "lib/common/field_table.h"
#include "lib/common/yaml_reader.h"

namespace unveil {

std::optional<SafetyParams> SafetyFromFlags(const std::optional<std::string>& safety,
                                            const std::optional<std::string>& unknown, bool on_by_default) {
  bool on = on_by_default;
  if (safety) {
    UNVEIL_THROW_UNLESS(*safety == "on" || *safety == "off", "--safety must be on or off, got '" << *safety << "'");
    on = *safety == "on";
  }
  if (unknown) {
    UNVEIL_THROW_UNLESS(on, "--safety-unknown needs --safety on");
    UNVEIL_THROW_UNLESS(ParseUnknownSpace(*unknown),
                        "--safety-unknown must be free, blind or unseen, got '" << *unknown << "'");
  }
  if (!on) return std::nullopt;
  SafetyParams params;
  if (unknown) params.unknown = *ParseUnknownSpace(*unknown);
  return params;
}

std::string SafetyFlagHelp(bool on_by_default, const std::string& qualifier) {
  return std::string("on|off: the safety filter between the controller and the arm (lib/safety/safety_filter.h; "
                     "default ") +
         (on_by_default ? "on" : "off") + qualifier + ")";
}

std::string SafetyUnknownFlagHelp() {
  return std::string("free|blind|unseen: the safety filter's unseen space: free; occupied in the camera's blind "
                     "zone; or that and, for the arm's links, occupied wherever the camera has not seen nor the arm "
                     "been (default ") +
         ToString(SafetyParams().unknown) + ")";
}

RobotCell LoadSafetyCell(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path, "file");
  UNVEIL_THROW_UNLESS(!root.IsMap() || root["robot"].IsDefined(),
                      path << ": no robot map: the safety filter needs the arm's base and its camera's mount "
                              "(robot: {base}, camera: {mount}; lib/robot/robot_cell.h), or --safety off");
  return ReadRobotCell(YamlReader{path}, root);
}

namespace {

FieldTable<SafetyParams> SafetyParameterFields() {
  using P = SafetyParams;
  FieldTable<P> t;
  t.push_back({"unknown", "", 0, [](const P& p) -> FieldValue { return std::string(ToString(p.unknown)); }});
  t.push_back(MemberField("margin", "m", &P::margin));
  t.push_back(MemberField("influence", "m", &P::influence));
  t.push_back(MemberField("approach_speed", "m/s", &P::approach_speed));
  t.push_back(MemberField("rotation_length", "m", &P::rotation_length));
  t.push_back(MemberField("start_clearance", "m", &P::start_clearance));
  t.push_back({"voxel_size", "m", 0, [](const P& p) -> FieldValue { return p.map.voxel_size; }});
  return t;
}

}  // namespace

nlohmann::ordered_json SafetyParamsJson(const std::optional<SafetyParams>& params) {
  return params ? ToJsonObject(*params, SafetyParameterFields()) : nlohmann::ordered_json("off");
}

}  // namespace unveil
