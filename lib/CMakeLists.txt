add_library(unveil
  controller/region_reaching.cc
  controller/occlusion_field.cc
  controller/unveil_task.cc
  controller/task_params_file.cc
)
target_include_directories(unveil PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(unveil SYSTEM PUBLIC ${VISP_INCLUDE_DIRS})
target_link_libraries(unveil PUBLIC Eigen3::Eigen ${VISP_LIBRARIES} PRIVATE yaml-cpp unveil_warnings)
