# libunveil_sim: the simulators (scenes, ray-cast camera, UR5e, free camera),
# the robot and sensor implementations the servo loop drives in simulation,
# the paper's study and the vine experiment, and the simulated robot as an
# LCM node.
add_library(unveil_sim
  se3.cc
  primitive.cc
  scene_world.cc
  paper_scenes.cc
  paper_sensor.cc
  free_camera.cc
  study_config.cc
  scene_result.cc
  paper_study.cc
  study_files.cc
  synthetic_frames.cc
  ur5e.cc
  ur5e_robot.cc
  raycast_camera.cc
  camera_sensor.cc
  perception_faults.cc
  scene_file.cc
  closed_loop.cc
  run_files.cc
  vine_study.cc
  sim_node.cc
  sim_process.cc
)
target_link_libraries(unveil_sim PUBLIC unveil unveil_perception unveil_lcm unveil_bullet Threads::Threads PRIVATE yaml-cpp unveil_warnings)
