#include "lib/safety/safety_flags.h"

#include <cmath>

#include "lib/common/check.h"
#include "lib/common/field_table.h"
#include "lib/common/yaml_reader.h"

namespace unveil {

std::optional<SafetyParams> SafetyFromFlags(const SafetyFlags& flags, bool on_by_default) {
  bool on = on_by_default;
  if (flags.safety) {
    UNVEIL_THROW_UNLESS(*flags.safety == "on" || *flags.safety == "off",
                        "--safety must be on or off, got '" << *flags.safety << "'");
    on = *flags.safety == "on";
  }
  if (flags.unknown) {
    UNVEIL_THROW_UNLESS(on, "--safety-unknown needs --safety on");
    UNVEIL_THROW_UNLESS(ParseUnknownSpace(*flags.unknown),
                        "--safety-unknown must be free, blind or unseen, got '" << *flags.unknown << "'");
  }
  if (!on) {
    UNVEIL_THROW_UNLESS(!flags.start_clearance, "--safety-start-clearance needs --safety on");
    UNVEIL_THROW_UNLESS(!flags.margin, "--safety-margin needs --safety on");
    UNVEIL_THROW_UNLESS(!flags.influence, "--safety-influence needs --safety on");
    return std::nullopt;
  }
  SafetyParams params;
  if (flags.unknown) params.unknown = *ParseUnknownSpace(*flags.unknown);
  if (flags.start_clearance) {
    UNVEIL_THROW_UNLESS(params.unknown == UnknownSpace::kUnseenOccupied,
                        "--safety-start-clearance is for --safety-unknown unseen, got "
                            << ToString(params.unknown));
    UNVEIL_THROW_UNLESS(std::isfinite(*flags.start_clearance) && *flags.start_clearance >= 0.0,
                        "--safety-start-clearance must be >= 0 m, got " << *flags.start_clearance);
    params.start_clearance = *flags.start_clearance;
  }
  if (flags.margin) {
    UNVEIL_THROW_UNLESS(std::isfinite(*flags.margin) && *flags.margin >= 0.0,
                        "--safety-margin must be >= 0 m, got " << *flags.margin);
    params.margin = *flags.margin;
  }
  if (flags.influence) params.influence = *flags.influence;
  UNVEIL_THROW_UNLESS(std::isfinite(params.influence) && params.influence > params.margin,
                      "--safety-influence must be > the margin (" << FormatNumber(params.margin, 0) << " m), got "
                                                                 << FormatNumber(params.influence, 0));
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

std::string SafetyStartClearanceFlagHelp() {
  return "m: with --safety-unknown unseen, the space within this distance of the arm's bodies at the first "
         "filtered step is taken as swept, free of obstacles: the operator vouches for it (default " +
         FormatNumber(SafetyParams().start_clearance, 0) + ")";
}

std::string SafetyMarginFlagHelp() {
  return "m: the clearance the safety filter keeps between every body of the arm and what the camera has seen "
         "(default " +
         FormatNumber(SafetyParams().margin, 0) + ")";
}

std::string SafetyInfluenceFlagHelp() {
  return "m: the clearance below which the safety filter slows a body's approach, to zero at --safety-margin "
         "(default " +
         FormatNumber(SafetyParams().influence, 0) + ")";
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
