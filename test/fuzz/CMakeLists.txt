# Fuzz targets (issue 12): one per parser of outside data. Each defines
# LLVMFuzzerTestOneInput. With UNVEIL_FUZZ (preset asan: clang, ASan + UBSan)
# they are libFuzzer fuzzers that scripts/fuzz.sh runs; without it they link
# replay_main.cc. Either way ctest runs each on its corpus, corpus/NAME/
# (every seed, every input a fuzzer kept, every past finding).
set(UNVEIL_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

function(unveil_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cc)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN} unveil_warnings)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  if(UNVEIL_FUZZ)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    # -runs=0: run the corpus, do not fuzz (and so write nothing into it).
    add_test(NAME fuzz_${name}_corpus COMMAND fuzz_${name} -runs=0 ${UNVEIL_FUZZ_CORPUS}/${name})
  else()
    target_sources(fuzz_${name} PRIVATE replay_main.cc)
    add_test(NAME fuzz_${name}_corpus COMMAND fuzz_${name} ${UNVEIL_FUZZ_CORPUS}/${name})
  endif()
endfunction()

unveil_fuzz_target(pcd_file unveil_perception pcl_common)
target_include_directories(fuzz_pcd_file SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
unveil_fuzz_target(rgbd_frame unveil_perception)
unveil_fuzz_target(rgbd_frame_stream unveil_perception)
unveil_fuzz_target(intrinsics_yaml unveil_perception)
unveil_fuzz_target(segmentation_yaml unveil_perception)
unveil_fuzz_target(task_params_yaml unveil)
unveil_fuzz_target(roi_yaml unveil)
unveil_fuzz_target(scene_yaml unveil_sim)
unveil_fuzz_target(mesh_file unveil_sim)
unveil_fuzz_target(lcm_messages unveil_lcm)
unveil_fuzz_target(lcm_log unveil_log_replay)
unveil_fuzz_target(handeye_pairs unveil_calibration)
unveil_fuzz_target(ur_states unveil_ur)

# The seeds' writer (not run by ctest: its output is in corpus/, committed).
add_executable(write_seeds write_seeds.cc)
target_link_libraries(write_seeds PRIVATE unveil_perception unveil_calibration unveil_lcm unveil_ur pcl_common pcl_io unveil_warnings)
target_include_directories(write_seeds SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
set_target_properties(write_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
