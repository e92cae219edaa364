#include "lib/controller/task_params_file.h"

#include <type_traits>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "lib/common/field_table.h"
#include "lib/common/yaml_fields.h"

namespace unveil {
namespace {

// The fields of the file, each bound to its member of UnveilTaskParams.
std::vector<YamlField> Fields(UnveilTaskParams* p) {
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
      {"pivot_lever_ratio", &p->occlusion.pivot_lever_ratio},
      {"vc2_reference", &p->occlusion.reference},
      {"vc2_threads", &p->occlusion.threads},
      // unveil+ (--controller unveil+): each part, and its constants.
      {"plus_memory", &p->plus.memory},
      {"plus_memory_voxel", &p->plus.memory_voxel},
      {"plus_memory_sightings", &p->plus.memory_sightings},
      {"plus_search", &p->plus.search},
      {"plus_search_speed", &p->plus.search_speed},
      {"plus_search_period", &p->plus.search_period},
      {"plus_roll", &p->plus.roll},
      {"plus_k_roll", &p->plus.k_roll},
      {"plus_roll_tolerance", &p->plus.roll_tolerance},
      {"plus_margin", &p->plus.margin},
      {"plus_margin_distance", &p->plus.margin_distance},
      {"plus_k_margin", &p->plus.k_margin},
      {"plus_trim", &p->plus.trim},
      {"plus_trim_distance", &p->plus.trim_distance},
      // mts (--controller mts).
      {"mts_spacing", &p->mts.spacing},
      {"mts_speed", &p->mts.speed},
      {"mts_manipulability_weight", &p->mts.manipulability_weight},
      // nbv (--controller nbv).
      {"nbv_candidates", &p->nbv.candidates},
      {"nbv_cone", &p->nbv.cone},
      {"nbv_speed", &p->nbv.speed},
      {"nbv_gain", &p->nbv.gain},
      {"nbv_reached", &p->nbv.reached},
      {"nbv_min_improvement", &p->nbv.min_improvement},
  };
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
  json["controller"] = ControllerName(params.controller);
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
