# libunveil_sim: the simulator alone (scenes, the ray-cast camera and its
# perception faults, the triangle meshes (assimp, stb_image, Embree), the simulated UR5e (lib/robot's model), the free camera, the paper's scenes and their
# visibility sensor): the robots and sensors the servo loop drives in
# simulation. It links no LCM.
add_library(unveil_sim
  se3.cc
  primitive.cc
  texture.cc
  triangle_mesh.cc
  assimp_import.cc
  mesh_file.cc
  scene_geometry.cc
  embree_scene.cc
  plant_generator.cc
  scene_world.cc
  sphere_scenes.cc
  point_visibility_sensor.cc
  free_camera.cc
  synthetic_frames.cc
  ur5e_robot.cc
  raycast_camera.cc
  camera_sensor.cc
  perception_faults.cc
  scene_file.cc
  scene_collision.cc
  triangle_tree.cc
  handeye_views.cc
)
target_link_libraries(unveil_sim PUBLIC unveil unveil_perception unveil_calibration unveil_bullet Threads::Threads
                      PRIVATE yaml-cpp assimp::assimp embree PkgConfig::STB fcl unveil_warnings)

add_subdirectory(study)  # libunveil_study: experiments, studies, the comparison, their files
add_subdirectory(lcm)    # libunveil_sim_node: the simulated robot and camera as an LCM node
