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
  lcm/translators.cc
)
target_link_libraries(unveil_lcm PUBLIC unveil unveil_lcm_types PRIVATE unveil_warnings)

# Perception: OpenCV red segmentation, PCL labelled clouds and cloud files.
# The only library that compiles PCL headers (its public headers do not).
add_library(unveil_perception
  perception/intrinsics.cc
  perception/red_segmenter.cc
  perception/rgbd_to_cloud.cc
  perception/cloud_io.cc
)
target_include_directories(unveil_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(unveil_perception PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(unveil_perception
  PUBLIC unveil opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE pcl_common pcl_io pcl_filters unveil_warnings)

# Offline replay of recorded frames through perception and the servo task.
add_library(unveil_replay replay/replay.cc)
target_link_libraries(unveil_replay PUBLIC unveil_perception PRIVATE unveil_warnings)

# The servo as an LCM node (unveil-servo): clouds and robot state in, twists and status out.
add_library(unveil_servo servo/servo_node.cc)
target_link_libraries(unveil_servo PUBLIC unveil_lcm PRIVATE unveil_warnings)
target_sources(unveil_replay PRIVATE replay/lcm_log_replay.cc)
target_link_libraries(unveil_replay PUBLIC unveil_servo)
