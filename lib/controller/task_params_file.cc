#include "lib/controller/task_params_file.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "lib/common/check.h"

namespace unveil {
namespace {

// The fields of the file, each bound to its member of UnveilTaskParams.
std::vector<std::pair<const char*, double*>> Fields(UnveilTaskParams* p) {
  return {
      {"d_c", &p->occlusion.d_c},
      {"d_0", &p->occlusion.d_0},
      {"k", &p->occlusion.k},
      {"k_p", &p->reaching.k_p},
      {"k_o", &p->reaching.k_o},
      {"roi_radius", &p->reaching.roi_radius},
      {"max_linear_speed", &p->max_linear_speed},
      {"max_angular_speed", &p->max_angular_speed},
      {"filter_pole", &p->filter_pole},
      {"control_period", &p->control_period},
      {"input_timeout", &p->input_timeout},
      {"r_hat_floor_ratio", &p->occlusion.r_hat_floor_ratio},
      {"pivot_epsilon", &p->occlusion.pivot_epsilon},
  };
}

std::string Where(const std::string& path, const YAML::Node& node) {
  return path + ":" + std::to_string(node.Mark().line + 1);
}

}  // namespace

UnveilTaskParams LoadTaskParams(const std::string& path, const UnveilTaskParams& base) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    UNVEIL_THROW_UNLESS(false, path << ": cannot open the parameter file");
  } catch (const YAML::Exception& e) {
    UNVEIL_THROW_UNLESS(false, path << ":" << e.mark.line + 1 << ": not valid YAML: " << e.msg);
  }
  UNVEIL_THROW_UNLESS(root.IsMap() || root.IsNull(),
                      path << ": expected a map of parameter fields");
  UnveilTaskParams params = base;
  const auto fields = Fields(&params);
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    double* target = nullptr;
    for (const auto& field : fields) {
      if (key == field.first) target = field.second;
    }
    UNVEIL_THROW_UNLESS(target != nullptr, Where(path, entry.first) << ": unknown field '" << key << "'");
    const YAML::Node& value = entry.second;
    UNVEIL_THROW_UNLESS(value.IsScalar(), Where(path, value) << ": " << key << ": expected a number");
    try {
      *target = value.as<double>();
    } catch (const YAML::Exception&) {
      UNVEIL_THROW_UNLESS(false, Where(path, value) << ": " << key << ": expected a number, got '"
                                                    << value.Scalar() << "'");
    }
    // Validate each field where it is read, so the error carries its line.
    try {
      params.Validate();
    } catch (const InputError& e) {
      const std::string message = e.what();
      if (message.rfind(key + " ", 0) == 0) {
        UNVEIL_THROW_UNLESS(false, Where(path, value) << ": " << message);
      }
      // Another field is invalid: reported when it is read, or below.
    }
  }
  try {
    params.Validate();
  } catch (const InputError& e) {
    UNVEIL_THROW_UNLESS(false, path << ": " << e.what());
  }
  return params;
}

void SaveTaskParams(const std::string& path, const UnveilTaskParams& params) {
  UnveilTaskParams copy = params;
  std::ofstream out(path);
  UNVEIL_THROW_UNLESS(out.good(), path << ": cannot open for writing");
  out << std::setprecision(17);
  for (const auto& field : Fields(&copy)) {
    out << field.first << ": ";
    if (std::isinf(*field.second)) {
      out << (*field.second < 0 ? "-.inf" : ".inf");
    } else {
      out << *field.second;
    }
    out << '\n';
  }
  UNVEIL_THROW_UNLESS(out.good(), path << ": write failed");
}

}  // namespace unveil
