# The plotting script sits next to the executables so unveil-study finds it.
configure_file(plot_study.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/plot_study.py COPYONLY)
configure_file(plot_run.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/plot_run.py COPYONLY)
configure_file(plot_comparison.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/plot_comparison.py COPYONLY)

# The lcm-spy launcher, with the types jar's path filled in.
get_target_property(UNVEIL_TYPES_JAR unveil_lcm_types_jar JAR_FILE)
configure_file(unveil-spy.in ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/unveil-spy @ONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                                WORLD_READ WORLD_EXECUTE)
