# libunveil: the controller, the servo loop and its seams, the UR5e model and
# its collision bodies, the safety filter and its map, the one record
# writer, parameter files.
add_library(unveil
  controller/region_reaching.cc
  controller/occlusion_field.cc
  controller/occlusion_field_fast.cc
  controller/unveil_task.cc
  controller/unveil_plus.cc
  controller/registry.cc
  controller/reach.cc
  controller/paper.cc
  controller/mts.cc
  controller/nbv.cc
  controller/map_view_scorer.cc
  controller/task_params_file.cc
  common/yaml_fields.cc
  common/yaml_reader.cc
  common/field_table.cc
  common/ticks.cc
  common/byte_source.cc
  loop/settle_detector.cc
  loop/run_metrics.cc
  loop/step_record.cc
  loop/servo_loop.cc
  loop/control_step.cc
  loop/roi_file.cc
  loop/contact.cc
  robot/ur5e.cc
  robot/convex_distance.cc
  robot/ur5e_bodies.cc
  robot/robot_cell.cc
  robot/ur_driver.cc
  safety/projection_qp.cc
  safety/voxel_map.cc
  safety/safety_filter.cc
  safety/safety_flags.cc
)
target_include_directories(unveil PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(unveil SYSTEM PUBLIC ${VISP_INCLUDE_DIRS})
target_link_libraries(unveil PUBLIC Eigen3::Eigen ${VISP_LIBRARIES} nlohmann_json::nlohmann_json yaml-cpp
                      PRIVATE unveil_warnings)

# Calibration of the real cell: the camera's mount on the flange
# (unveil-handeye).
add_library(unveil_calibration calibration/hand_eye.cc calibration/chessboard.cc calibration/hand_eye_file.cc)
target_link_libraries(unveil_calibration PUBLIC unveil_perception PRIVATE opencv_imgproc opencv_imgcodecs opencv_calib3d unveil_warnings)

# LCM translators: messages <-> library structs (no transport inside).
add_library(unveil_lcm
  lcm/twist_translator.cc
  lcm/translators.cc
)
target_link_libraries(unveil_lcm PUBLIC unveil unveil_lcm_types PRIVATE unveil_warnings)

# Perception: OpenCV red segmentation, PCL labelled clouds, PCD files, RGB-D
# frame files. The only library that compiles PCL headers (its public headers
# do not).
add_library(unveil_perception
  perception/intrinsics.cc
  perception/segmentation.cc
  perception/rgbd_to_cloud.cc
  perception/pcd_file.cc
  perception/rgbd_frame_file.cc
  perception/rgbd_frame_stream.cc
  perception/replay_inputs.cc
)
target_include_directories(unveil_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(unveil_perception PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(unveil_perception
  PUBLIC unveil opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE pcl_common pcl_io pcl_filters unveil_warnings)

# Fitting the segmentation's colour model to labelled images
# (unveil-fit-segmentation).
add_library(unveil_segmentation_fit perception/segmentation_fit.cc)
target_link_libraries(unveil_segmentation_fit PUBLIC unveil_perception PRIVATE unveil_warnings)

# Offline replay of recorded frames through perception and the servo loop
# (no LCM, no simulator).
add_library(unveil_replay replay/replay.cc replay/recorded_frames.cc)
target_link_libraries(unveil_replay PUBLIC unveil_perception PRIVATE unveil_warnings)

# The servo as an LCM node (unveil-servo): clouds and robot state in, twists and status out.
add_library(unveil_servo servo/servo_node.cc servo/lcm_cloud_sensor.cc)
target_link_libraries(unveil_servo PUBLIC unveil_lcm PRIVATE unveil_warnings)

# unveil-ur's node: the UR5e driver between the bus and the bridge on ur_rtde.
add_library(unveil_ur ur/ur_node.cc ur/bridge_records.cc)
target_link_libraries(unveil_ur PUBLIC unveil_lcm PRIVATE unveil_warnings)

# unveil-camera-node: a camera's frames through perception onto the bus.
add_library(unveil_camera_node camera/camera_node.cc)
target_link_libraries(unveil_camera_node PUBLIC unveil_perception unveil_lcm PRIVATE unveil_warnings)

# Offline replay of an LCM log of a run through the servo node.
add_library(unveil_log_replay replay/lcm_log_replay.cc)
target_link_libraries(unveil_log_replay PUBLIC unveil_servo PRIVATE unveil_warnings)
