#include "lib/loop/roi_file.h"

#include "lib/common/yaml_reader.h"

namespace unveil {

RoiDescription ReadRoi(const YamlReader& reader, const YAML::Node& root) {
  RoiDescription roi;
  const YAML::Node map = reader.Required(root, "roi", "scene");
  reader.OnlyKeys(map, {"center", "radius"}, "roi");
  roi.center_W = reader.Vector<3>(reader.Required(map, "center", "roi"), "roi: center");
  roi.radius = reader.Number(reader.Required(map, "radius", "roi"), "roi: radius");
  UNVEIL_THROW_UNLESS(roi.radius > 0.0, reader.At(map["radius"]) << ": roi: radius must be > 0, got "
                                                                 << roi.radius);
  return roi;
}

RoiDescription LoadRoiFile(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path, "file");
  YamlReader reader{path};
  UNVEIL_THROW_UNLESS(root.IsMap(), path << ": expected a map with an 'roi' field");
  return ReadRoi(reader, root);
}

}  // namespace unveil
