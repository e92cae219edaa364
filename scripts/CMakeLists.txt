# The plotting scripts and their reader sit next to the executables, where the apps find them.
configure_file(plot_study.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/plot_study.py COPYONLY)
configure_file(plot_run.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/plot_run.py COPYONLY)
configure_file(plot_comparison.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/plot_comparison.py COPYONLY)
configure_file(plot_input.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/plot_input.py COPYONLY)

# The lcm-spy launcher, with the types jar's path filled in.
get_target_property(UNVEIL_TYPES_JAR unveil_lcm_types_jar JAR_FILE)
configure_file(unveil-spy.in ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/unveil-spy @ONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                                WORLD_READ WORLD_EXECUTE)
