#include "lib/controller/task_params_file.h"

#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "lib/common/field_table.h"
#include "lib/common/yaml_fields.h"

namespace unveil {
namespace {

// The fields of the file, each bound to its member of UnveilTaskParams.
// Then every controller's own (lib/controller/registry.h).
std::vector<YamlField> Fields(UnveilTaskParams* p) {
  std::vector<YamlField> fields = {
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
      {"pivot_lever_ratio", &p->occlusion.pivot_lever_ratio},
      {"vc2_reference", &p->occlusion.reference},
      {"vc2_threads", &p->occlusion.threads},
  };
  for (const YamlField& f : p->own.Fields()) fields.push_back(f);
  std::set<std::string> names;  // a controller's field named as the shell's would be read twice
  for (const YamlField& f : fields) {
    if (!names.insert(f.name).second) throw std::logic_error(std::string("task file: field '") + f.name + "' twice");
  }
  return fields;
}

}  // namespace

UnveilTaskParams LoadTaskParams(const std::string& path, const UnveilTaskParams& base) {
  UnveilTaskParams params = base;
  ReadYamlFields(path, Fields(&params), [&params]() { params.Validate(); });
  return params;
}

void SaveTaskParams(const std::string& path, const UnveilTaskParams& params) {
  UnveilTaskParams copy = params;
  WriteYamlFields(path, Fields(&copy));
}

nlohmann::ordered_json TaskParamsJson(const UnveilTaskParams& params) {
  UnveilTaskParams copy = params;
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  json["controller"] = params.controller;
  for (const YamlField& field : Fields(&copy)) {
    const FieldValue value = std::visit(
        [](auto* target) {
          using T = std::remove_cv_t<std::remove_pointer_t<decltype(target)>>;
          if constexpr (std::is_same_v<T, int>) {
            return FieldValue(static_cast<long long>(*target));
          } else if constexpr (std::is_same_v<T, YamlBlock>) {
            return FieldValue();  // (the task's fields have no block)
          } else {
            return FieldValue(*target);
          }
        },
        field.target);
    json[field.name] = ToJson(value, 0);
  }
  return json;
}

}  // namespace unveil
