#include "lib/common/yaml_reader.h"

namespace unveil {

YAML::Node LoadYamlFile(const std::string& path, const std::string& what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    UNVEIL_THROW_UNLESS(false, path << ": cannot open the " << what);
  } catch (const YAML::Exception& e) {
    UNVEIL_THROW_UNLESS(false, path << ":" << e.mark.line + 1 << ": not valid YAML: " << e.msg);
  }
  return {};
}

}  // namespace unveil
