# libunveil_sim_node: the simulated UR5e and its camera (the simulator's
# SimulatedUr5e and CameraSensor) as an LCM node, and the process loop of
# unveil-sim; its run files are the experiment's.
add_library(unveil_sim_node sim_node.cc sim_process.cc)
target_link_libraries(unveil_sim_node PUBLIC unveil_sim unveil_study unveil_lcm PRIVATE unveil_warnings)
