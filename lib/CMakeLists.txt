add_library(unveil
  controller/region_reaching.cc
  controller/occlusion_field.cc
  controller/unveil_task.cc
  controller/task_params_file.cc
  common/yaml_fields.cc
)
target_include_directories(unveil PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(unveil SYSTEM PUBLIC ${VISP_INCLUDE_DIRS})
target_link_libraries(unveil PUBLIC Eigen3::Eigen ${VISP_LIBRARIES} PRIVATE yaml-cpp unveil_warnings)

# LCM translators: messages <-> library structs (no transport inside).
add_library(unveil_lcm
  lcm/twist_translator.cc
)
target_link_libraries(unveil_lcm PUBLIC unveil unveil_lcm_types PRIVATE unveil_warnings)
