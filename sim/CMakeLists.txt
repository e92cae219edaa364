add_library(unveil_sim
  se3.cc
  primitive.cc
  scene_world.cc
  paper_scenes.cc
  study.cc
  synthetic_frames.cc
  ur5e.cc
  raycast_camera.cc
  scene_file.cc
  closed_loop.cc
  vine_study.cc
  sim_node.cc
)
target_link_libraries(unveil_sim PUBLIC unveil unveil_perception unveil_lcm unveil_bullet Threads::Threads PRIVATE yaml-cpp unveil_warnings)
