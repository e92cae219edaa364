# libunveil_study: runs on the simulator (the closed-loop experiment and its
# files), the paper's study and the vine studies, their protocols, the
# comparison, shards and merges. It links the simulator, not LCM.
add_library(unveil_study
  study_config.cc
  scene_result.cc
  paper_study.cc
  study_files.cc
  closed_loop.cc
  run_files.cc
  start_pose.cc
  plant_scenes.cc
  vine_study.cc
  study_request.cc
)
target_link_libraries(unveil_study PUBLIC unveil_sim PRIVATE unveil_warnings)
