# Generates the C++ headers of the LCM types with lcm-gen (Debian's LCM 1.3.1
# ships no CMake package, so no lcm_wrap_types). Consumers link unveil_lcm_types
# and include "unveil/<type>.hpp".
file(GLOB UNVEIL_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(UNVEIL_LCM_CPP_DIR ${CMAKE_CURRENT_BINARY_DIR}/cpp)
set(headers)
foreach(lcm_file ${UNVEIL_LCM_FILES})
  get_filename_component(type ${lcm_file} NAME_WE)
  list(APPEND headers ${UNVEIL_LCM_CPP_DIR}/unveil/${type}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${headers}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${UNVEIL_LCM_CPP_DIR} ${UNVEIL_LCM_FILES}
  DEPENDS ${UNVEIL_LCM_FILES}
  COMMENT "lcm-gen: C++ headers of the unveil LCM types"
  VERBATIM)
add_custom_target(unveil_lcm_gen DEPENDS ${headers})
add_library(unveil_lcm_types INTERFACE)
add_dependencies(unveil_lcm_types unveil_lcm_gen)
target_include_directories(unveil_lcm_types SYSTEM INTERFACE ${UNVEIL_LCM_CPP_DIR})
target_link_libraries(unveil_lcm_types INTERFACE PkgConfig::LCM)
