# The plotting script sits next to the executables so unveil-study finds it.
configure_file(plot_study.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/plot_study.py COPYONLY)
configure_file(plot_run.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/plot_run.py COPYONLY)
