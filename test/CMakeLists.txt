find_package(GTest REQUIRED)
include(GoogleTest)

# The tests of the threaded parts, labelled "threads": the study's workers
# (study_test), the camera's worker thread and render threads (lcm_loop_test,
# raycast_camera_test, closed_loop_test), the helper thread of the LCM
# processes, the parallel exact v_c2. ThreadSanitizer runs them (preset tsan,
# scripts/sanitize.sh builds only these: target unveil_threaded_tests).
set(UNVEIL_THREADED_TESTS helper_thread_test occlusion_field_fast_test raycast_camera_test closed_loop_test
    study_test lcm_loop_test)
# Label "heavy": whole studies that repeat, at several times the cost, study
# code that lighter tests run too; the sanitizer suite leaves them out
# (CMakePresets.json), the release suite runs them.
set(UNVEIL_HEAVY_TESTS vine_study_search_test)

function(unveil_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main unveil_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test)
  set(labels "")
  if(name IN_LIST UNVEIL_THREADED_TESTS)
    set(labels threads)
  elseif(name IN_LIST UNVEIL_HEAVY_TESTS)
    set(labels heavy)
  endif()
  # Sanitized builds run several times slower: a longer discovery timeout.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS "${labels}")
endfunction()

unveil_test(region_reaching_test unveil)
unveil_test(occlusion_field_test unveil)
unveil_test(occlusion_field_fast_test unveil_perception)
target_compile_definitions(occlusion_field_fast_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
unveil_test(unveil_task_test unveil)
unveil_test(task_params_file_test unveil)
unveil_test(settle_detector_test unveil)
unveil_test(check_test unveil)
unveil_test(helper_thread_test unveil)
unveil_test(controllers_test unveil)
unveil_test(controller_registry_test unveil_servo)
unveil_test(servo_safety_test unveil_servo)
unveil_test(adversarial_clouds_test unveil)
unveil_test(roi_file_test unveil)
target_compile_definitions(roi_file_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
unveil_test(servo_loop_test unveil)
unveil_test(field_table_test unveil)
unveil_test(ticks_test unveil)
target_compile_definitions(task_params_file_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
unveil_test(twist_translator_test unveil_lcm)
unveil_test(translators_test unveil_lcm)
unveil_test(segmentation_test unveil_sim)
target_compile_definitions(segmentation_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
unveil_test(segmentation_fit_test unveil_segmentation_fit opencv_imgcodecs)
unveil_test(depth_artefacts_test unveil_study)
target_compile_definitions(depth_artefacts_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_definitions(segmentation_fit_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
# Tests that look inside PCL clouds compile PCL headers themselves.
function(unveil_pcl_test name)
  unveil_test(${name} ${ARGN} pcl_common pcl_io pcl_filters)
  target_include_directories(${name} SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(${name} PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endfunction()
unveil_pcl_test(rgbd_to_cloud_test unveil_perception)
unveil_pcl_test(perception_files_test unveil_perception)
unveil_test(replay_test unveil_replay)
target_compile_definitions(replay_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
unveil_test(se3_test unveil_sim)
unveil_test(ur5e_test unveil_sim)
unveil_test(ur5e_bodies_test unveil)
unveil_test(ur_driver_test unveil)
unveil_test(ur_node_test unveil_ur)
unveil_test(camera_node_test unveil_camera_node)
unveil_test(convex_distance_test unveil)
unveil_test(hand_eye_test unveil_calibration)
unveil_test(rgbd_frame_stream_test unveil_perception)
unveil_test(handeye_views_test unveil_sim)
target_compile_definitions(handeye_views_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
unveil_test(projection_qp_test unveil)
unveil_test(voxel_map_test unveil)
unveil_test(nbv_map_test unveil)
unveil_test(safety_filter_test unveil)
unveil_test(scene_collision_test unveil_sim)
unveil_test(triangle_tree_test unveil_sim fcl)
unveil_test(collision_accounting_test unveil_study)
target_compile_definitions(collision_accounting_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
unveil_test(raycast_camera_test unveil_sim)
target_compile_definitions(raycast_camera_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
unveil_test(scene_file_test unveil_sim)
unveil_test(mesh_scene_test unveil_sim)
unveil_test(scene_scaling_test unveil_sim)
target_compile_definitions(mesh_scene_test PRIVATE UNVEIL_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
unveil_test(plant_generator_test unveil_sim)
unveil_test(plant_scenes_test unveil_study)
target_compile_definitions(plant_scenes_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
unveil_test(embree_scene_test unveil_sim)
target_compile_definitions(embree_scene_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_definitions(scene_file_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
unveil_test(closed_loop_test unveil_study)
unveil_test(perception_faults_test unveil_sim)
unveil_test(vine_study_test unveil_study)
target_compile_definitions(vine_study_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
unveil_test(vine_study_search_test unveil_study)
target_compile_definitions(vine_study_search_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
# The fault tests' bad messages, for the in-process loop and the two processes.
add_library(unveil_bad_messages STATIC bad_messages.cc)
target_link_libraries(unveil_bad_messages PUBLIC unveil_lcm PRIVATE unveil_warnings)
add_executable(ur_twist_source ur_twist_source.cc)
target_link_libraries(ur_twist_source PRIVATE unveil_lcm unveil_warnings)
set_target_properties(ur_twist_source PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test)
add_executable(lcm_bad_messages lcm_bad_messages.cc)
target_link_libraries(lcm_bad_messages PRIVATE unveil_bad_messages unveil_warnings)
set_target_properties(lcm_bad_messages PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test)
unveil_test(lcm_loop_test unveil_sim_node unveil_servo unveil_log_replay unveil_bad_messages)
target_compile_definitions(lcm_loop_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_definitions(closed_loop_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
unveil_test(scene_world_test unveil_sim)
unveil_test(sphere_scenes_test unveil_sim)
unveil_test(study_test unveil_study)
unveil_test(study_request_test unveil_study)
target_compile_definitions(study_request_test PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
unveil_test(point_visibility_sensor_test unveil_study)

add_custom_target(unveil_threaded_tests DEPENDS ${UNVEIL_THREADED_TESTS})

# Every parser of outside data, fuzzed: the targets replay their corpus.
add_subdirectory(fuzz)

# The executable's command line: bad flags give one error line.
add_test(NAME unveil_study_cli COMMAND ${CMAKE_COMMAND}
         -DSTUDY=$<TARGET_FILE:unveil-study> -DOUT=${CMAKE_BINARY_DIR}/test/study_cli
         -P ${CMAKE_CURRENT_SOURCE_DIR}/unveil_study_cli_test.cmake)

add_test(NAME sample_files_regenerate COMMAND ${CMAKE_COMMAND}
         -DMAKE_SAMPLES=$<TARGET_FILE:unveil-make-samples> -DOUT=${CMAKE_BINARY_DIR}/test/samples_check
         -DSHIPPED=${PROJECT_SOURCE_DIR}/data/samples
         -P ${CMAKE_CURRENT_SOURCE_DIR}/sample_files_test.cmake)
add_test(NAME unveil_fit_segmentation_cli COMMAND ${CMAKE_COMMAND}
         -DFIT=$<TARGET_FILE:unveil-fit-segmentation> -DREPLAY=$<TARGET_FILE:unveil-replay>
         -DOUT=${CMAKE_BINARY_DIR}/test/fit_segmentation_cli -DSAMPLES=${PROJECT_SOURCE_DIR}/data/samples
         -P ${CMAKE_CURRENT_SOURCE_DIR}/unveil_fit_segmentation_cli_test.cmake)
add_test(NAME box_masks_script COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/box_masks_test.py
         ${PROJECT_SOURCE_DIR}/scripts/box_masks.py)
add_test(NAME plot_scripts COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_scripts_test.py
         ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
# The RealSense recorder through the SDK's software device (pyrealsense2 from
# PyPI in a virtual environment of the build); skipped where it cannot be installed.
add_test(NAME record_realsense COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/record_realsense_test.sh
         ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/realsense-venv ${CMAKE_BINARY_DIR}/test/record_realsense
         $<TARGET_FILE:unveil-replay>)
set_tests_properties(record_realsense PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
add_test(NAME unveil_replay_cli COMMAND ${CMAKE_COMMAND}
         -DREPLAY=$<TARGET_FILE:unveil-replay> -DOUT=${CMAKE_BINARY_DIR}/test/replay_cli
         -DSAMPLES=${PROJECT_SOURCE_DIR}/data/samples
         -P ${CMAKE_CURRENT_SOURCE_DIR}/unveil_replay_cli_test.cmake)

# The golden outputs recorded before the loops were made one (test/golden/golden.sh).
add_executable(golden_compare golden_compare.cc)
target_link_libraries(golden_compare PRIVATE nlohmann_json::nlohmann_json unveil_warnings)
set_target_properties(golden_compare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test)
add_test(NAME golden_outputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden.sh check
         ${CMAKE_BINARY_DIR}/bin ${CMAKE_BINARY_DIR}/test/golden $<TARGET_FILE:golden_compare>)
set_tests_properties(golden_outputs PROPERTIES TIMEOUT 300)

# A study's shards, merged, equal its single run.
add_test(NAME study_shards COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_shards_test.sh
         ${CMAKE_BINARY_DIR}/bin $<TARGET_FILE:golden_compare>)
set_tests_properties(study_shards PROPERTIES TIMEOUT 900)  # (several times slower under ASan)
# The same on a one-node Slurm cluster the test starts: a plant study as a job array.
# Label "cluster": left out of the sanitizer suites (its unveil-study is study_shards').
add_test(NAME slurm_array COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_test.sh
         ${CMAKE_BINARY_DIR}/bin $<TARGET_FILE:golden_compare>)
set_tests_properties(slurm_array PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS cluster)
add_test(NAME study_compare COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_compare_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(study_compare PROPERTIES TIMEOUT 300)
# Every protocol once, with its figures.
add_test(NAME study_protocols COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_protocols_test.sh
         ${CMAKE_BINARY_DIR}/bin ${CMAKE_BINARY_DIR}/test/study_protocols)
set_tests_properties(study_protocols PROPERTIES TIMEOUT 300)
add_test(NAME handeye_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/handeye_cli_test.sh
         ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}/data/scenes/vine.yaml ${CMAKE_BINARY_DIR}/test/handeye_cli)
set_tests_properties(handeye_cli PROPERTIES TIMEOUT 300)
add_test(NAME own_scene_study COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/own_scene_study_test.sh
         ${CMAKE_BINARY_DIR}/bin ${CMAKE_BINARY_DIR}/test/own_scene_study)
set_tests_properties(own_scene_study PROPERTIES TIMEOUT 300)

# The layering on the executables (and at configure time: unveil_check_no_link
# in CMakeLists.txt): the servo and the replay link no simulator (no Bullet);
# the simulator and the studies link no LCM (liblcm.so, not liblcms2).
add_test(NAME product_links_no_simulator COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/links_none_of_test.sh simulator
         "bullet|Bullet"
         "unveil::(RaycastCamera|SceneWorld|SimNode|SimulatedUr5e|CameraSensor|PointVisibilitySensor|FreeCamera|LoadSceneFile|RunClosedLoop|RunScene)"
         $<TARGET_FILE:unveil-servo> $<TARGET_FILE:unveil-replay>)
add_test(NAME simulator_links_no_lcm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/links_none_of_test.sh LCM
         "liblcm[.]so"
         "unveil::(SimNode|ServoNode|LcmCloudSensor|RunSimProcess|ToCloudMessage|ToTwistMessage)|lcm::LCM"
         $<TARGET_FILE:unveil-study> $<TARGET_FILE:unveil-experiment> $<TARGET_FILE:unveil-make-samples>)

# Benchmarks: built, not run by ctest (a time is never asserted in a test).
if(UNVEIL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(unveil-perception-benchmark perception_benchmark.cc)
  target_link_libraries(unveil-perception-benchmark PRIVATE unveil_sim benchmark::benchmark unveil_warnings)
  # The benchmarks with fixed case names: build/bin/unveil-bench.
  add_executable(unveil-bench bench.cc)
  target_link_libraries(unveil-bench PRIVATE unveil_study benchmark::benchmark octomap unveil_warnings)  # octomap: safety/map_update_octomap_256x144
  target_compile_definitions(unveil-bench PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  add_executable(unveil-lcm-benchmark lcm_latency_benchmark.cc)
  target_link_libraries(unveil-lcm-benchmark PRIVATE unveil_study unveil_servo benchmark::benchmark unveil_warnings)
  target_compile_definitions(unveil-lcm-benchmark PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endif()

# LCM's Java library decodes our messages (the types jar lcm-spy loads).
add_executable(lcm_log_writer lcm_log_writer.cc)
target_link_libraries(lcm_log_writer PRIVATE unveil_lcm unveil_warnings)
set_target_properties(lcm_log_writer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test)
add_jar(decode_log_jar SOURCES java/DecodeLog.java java/Listen.java INCLUDE_JARS ${LCM_JAR} unveil_lcm_types_jar
        OUTPUT_NAME decode_log OUTPUT_DIR ${CMAKE_BINARY_DIR}/test)
get_target_property(UNVEIL_TYPES_JAR unveil_lcm_types_jar JAR_FILE)
get_target_property(UNVEIL_DECODE_JAR decode_log_jar JAR_FILE)
add_test(NAME lcm_java_decodes_our_messages COMMAND ${CMAKE_COMMAND}
         -DWRITER=$<TARGET_FILE:lcm_log_writer> -DOUT=${CMAKE_BINARY_DIR}/test/messages.lcm
         -DJAVA=${Java_JAVA_EXECUTABLE} -DCLASSPATH=${LCM_JAR}:${UNVEIL_TYPES_JAR}:${UNVEIL_DECODE_JAR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/java_decode_test.cmake)

# The two LCM processes over udpm on this host.
add_test(NAME lcm_processes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lcm_processes_test.sh
         ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}/data/scenes/vine.yaml ${CMAKE_BINARY_DIR}/test/lcm_processes
         $<TARGET_FILE:lcm_bad_messages>
         "${Java_JAVA_EXECUTABLE} -Djava.net.preferIPv4Stack=true -cp ${LCM_JAR}:${UNVEIL_TYPES_JAR}:${UNVEIL_DECODE_JAR}")
set_tests_properties(lcm_processes PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)

# unveil-ur against the ur_rtde stand-in: the stale-twist stop, the limits,
# a protective stop, the dry run (docs/real-cell.md).
add_test(NAME ur_driver_process COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ur_driver_process_test.sh
         ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin ${CMAKE_BINARY_DIR}/test ${CMAKE_BINARY_DIR}/test/ur_driver_process)
set_tests_properties(ur_driver_process PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)

# The bridge's calls against the installed ur_rtde (PyPI; skipped with the
# reason where it cannot be installed).
add_test(NAME ur_rtde_api COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ur_rtde_api_test.sh
         ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/ur-venv ${CMAKE_BINARY_DIR}/test/ur_rtde_api ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(ur_rtde_api PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# unveil-camera through the RealSense SDK's software device: live at 30 and
# 15 Hz (latency, loss) and a recording played back (each point at its pixel).
add_test(NAME unveil_camera COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/unveil_camera_test.sh
         ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/realsense-venv ${CMAKE_BINARY_DIR}/test/unveil_camera ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(unveil_camera PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)

# scripts/run_cell.sh with its stand-ins: a recording for the camera, the
# ur_rtde stand-in for the arm, the servo between them.
add_test(NAME cell_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cell_script_test.sh
         ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/realsense-venv ${CMAKE_BINARY_DIR}/test/cell_script ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(cell_script PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)

# The hand-eye pairs recorder on the simulator's board images through the
# RealSense software device, then unveil-handeye on what it wrote.
add_test(NAME record_handeye_pairs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/record_handeye_pairs_test.sh
         ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/realsense-venv ${CMAKE_BINARY_DIR}/test/record_handeye_pairs ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(record_handeye_pairs PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# The soak: simulator and servo nodes for simulated minutes (the full 30:
# build/test/lcm_soak --minutes 30; docs/robustness.md).
add_executable(lcm_soak lcm_soak.cc)
target_link_libraries(lcm_soak PRIVATE unveil_sim_node unveil_servo unveil_warnings)
target_compile_definitions(lcm_soak PRIVATE UNVEIL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
set_target_properties(lcm_soak PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test)
if(UNVEIL_SANITIZE)
  # Instrumented, it runs about 35 times slower: 12 simulated seconds, restarts every 4.
  add_test(NAME lcm_soak_short COMMAND lcm_soak --minutes 0.2 --restart-every 4)
else()
  add_test(NAME lcm_soak_short COMMAND lcm_soak --minutes 2)
endif()
set_tests_properties(lcm_soak_short PROPERTIES TIMEOUT 600)

# The two processes with every core busy (a CPU hog of the test's own).
add_test(NAME lcm_load COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lcm_load_test.sh
         ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}/data/scenes/vine.yaml ${CMAKE_BINARY_DIR}/test/lcm_load)
set_tests_properties(lcm_load PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# README command (1): the LCM demo script writes the experiment's files and figures.
add_test(NAME lcm_demo_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lcm_demo_script_test.sh
         ${CMAKE_BINARY_DIR}/test/lcm_demo ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(lcm_demo_script PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)

# README.md and docs/*.md: every relative link and named file exists; README.md at most 260 lines.
add_test(NAME doc_links COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/doc_links_test.sh ${PROJECT_SOURCE_DIR})
