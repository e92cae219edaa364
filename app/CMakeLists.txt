add_executable(unveil-study unveil_study.cc)
target_link_libraries(unveil-study PRIVATE unveil_study CLI11::CLI11 unveil_warnings)
target_compile_definitions(unveil-study PRIVATE UNVEIL_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/data/scenes/vine.yaml")

add_executable(unveil-replay unveil_replay.cc)
target_link_libraries(unveil-replay PRIVATE unveil_replay unveil_log_replay CLI11::CLI11 unveil_warnings)

add_executable(unveil-make-samples unveil_make_samples.cc)
target_link_libraries(unveil-make-samples PRIVATE unveil_sim unveil_warnings)

add_executable(unveil-experiment unveil_experiment.cc)
target_link_libraries(unveil-experiment PRIVATE unveil_study CLI11::CLI11 unveil_warnings)

add_executable(unveil-sim unveil_sim.cc)
target_link_libraries(unveil-sim PRIVATE unveil_sim_node CLI11::CLI11 unveil_warnings)
add_executable(unveil-servo unveil_servo.cc)
target_link_libraries(unveil-servo PRIVATE unveil_servo CLI11::CLI11 unveil_warnings)

add_executable(unveil-fit-segmentation unveil_fit_segmentation.cc)
target_link_libraries(unveil-fit-segmentation PRIVATE unveil_segmentation_fit CLI11::CLI11 unveil_warnings)

add_executable(unveil-make-plant unveil_make_plant.cc)
target_link_libraries(unveil-make-plant PRIVATE unveil_sim CLI11::CLI11 unveil_warnings)

add_executable(unveil-handeye unveil_handeye.cc)
target_link_libraries(unveil-handeye PRIVATE unveil_calibration CLI11::CLI11 unveil_warnings)

add_executable(unveil-make-handeye-views unveil_make_handeye_views.cc)
target_link_libraries(unveil-make-handeye-views PRIVATE unveil_sim CLI11::CLI11 unveil_warnings)
target_compile_definitions(unveil-make-handeye-views PRIVATE UNVEIL_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/data/scenes/vine.yaml")

add_executable(unveil-ur-node unveil_ur_node.cc)
target_link_libraries(unveil-ur-node PRIVATE unveil_ur CLI11::CLI11 unveil_warnings)

add_executable(unveil-camera-node unveil_camera_node.cc)
target_link_libraries(unveil-camera-node PRIVATE unveil_camera_node CLI11::CLI11 unveil_warnings)
