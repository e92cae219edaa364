# Generates the C++ headers and a Java jar of the LCM types with lcm-gen (Debian's LCM 1.3.1
# ships no CMake package, so no lcm_wrap_types). C++ consumers link unveil_lcm_types and
# include "unveil/<type>.hpp"; the jar (build/lcm_types/unveil_lcm_types.jar) is what lcm-spy
# and other Java clients need to decode the channels.
file(GLOB UNVEIL_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(UNVEIL_LCM_CPP_DIR ${CMAKE_CURRENT_BINARY_DIR}/cpp)
set(UNVEIL_LCM_JAVA_DIR ${CMAKE_CURRENT_BINARY_DIR}/java)
set(headers)
set(java_sources)
foreach(lcm_file ${UNVEIL_LCM_FILES})
  get_filename_component(type ${lcm_file} NAME_WE)
  list(APPEND headers ${UNVEIL_LCM_CPP_DIR}/unveil/${type}.hpp)
  list(APPEND java_sources ${UNVEIL_LCM_JAVA_DIR}/unveil/${type}.java)
endforeach()
add_custom_command(
  OUTPUT ${headers} ${java_sources}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${UNVEIL_LCM_CPP_DIR}
                     --java --jpath ${UNVEIL_LCM_JAVA_DIR} ${UNVEIL_LCM_FILES}
  DEPENDS ${UNVEIL_LCM_FILES}
  COMMENT "lcm-gen: C++ headers and Java sources of the unveil LCM types"
  VERBATIM)
add_custom_target(unveil_lcm_gen DEPENDS ${headers} ${java_sources})
add_library(unveil_lcm_types INTERFACE)
add_dependencies(unveil_lcm_types unveil_lcm_gen)
target_include_directories(unveil_lcm_types SYSTEM INTERFACE ${UNVEIL_LCM_CPP_DIR})
target_link_libraries(unveil_lcm_types INTERFACE PkgConfig::LCM)

# The Java jar of the types.
set_source_files_properties(${java_sources} PROPERTIES GENERATED TRUE)
add_jar(unveil_lcm_types_jar SOURCES ${java_sources} INCLUDE_JARS ${LCM_JAR}
        OUTPUT_NAME unveil_lcm_types)
add_dependencies(unveil_lcm_types_jar unveil_lcm_gen)
