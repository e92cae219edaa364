cmake_minimum_required(VERSION 3.22)
# C is required: find_package(PCL) fails on Debian 12 with CXX alone (VTK's MPI::MPI_C).
project(unveil VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(UNVEIL_BUILD_TESTS "Build the unit tests" ON)
option(UNVEIL_BUILD_BENCHMARKS "Build the Google benchmarks" ON)
# Sanitizer builds (CMakePresets.json: asan, tsan). Every target of the project
# is instrumented; the Debian libraries it links are not.
set(UNVEIL_SANITIZE "" CACHE STRING
    "Sanitizers for every target: empty, 'address,undefined' or 'thread'")
# libFuzzer (clang only): the fuzz targets in test/fuzz become fuzzers. Without
# it they are built with a driver that replays their corpus, as a ctest test.
option(UNVEIL_FUZZ "Build test/fuzz's targets as libFuzzer fuzzers (clang)" OFF)
if(UNVEIL_SANITIZE)
  if(NOT UNVEIL_SANITIZE MATCHES "^(address,undefined|address|undefined|thread)$")
    message(FATAL_ERROR "unveil: UNVEIL_SANITIZE='${UNVEIL_SANITIZE}': expected "
                        "'address,undefined', 'address', 'undefined' or 'thread'")
  endif()
  # Any finding stops the program (a test fails rather than prints and goes on).
  # Line tables only (clang): reports keep file:line, and the build is about
  # a fifth faster than with full debug information.
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(unveil_debug_info -gline-tables-only)
  else()
    set(unveil_debug_info -g1)
  endif()
  add_compile_options(-fsanitize=${UNVEIL_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer
                      ${unveil_debug_info})
  add_link_options(-fsanitize=${UNVEIL_SANITIZE})
  # Their options and suppressions, in every executable (test/sanitizers/defaults.cc).
  add_library(unveil_sanitizer_defaults OBJECT test/sanitizers/defaults.cc)
  link_libraries(unveil_sanitizer_defaults)
endif()
if(UNVEIL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "unveil: UNVEIL_FUZZ needs clang (libFuzzer); "
                        "configure with -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 "
                        "(Debian packages clang-14 libclang-rt-14-dev) or use the preset 'asan'")
  endif()
  # Coverage for the fuzzers in every library they reach.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Every library the system is fixed to is found here, at configure time, so a
# missing Debian package fails now with its name rather than later in the build.
function(unveil_require found what package)
  if(NOT ${found})
    message(FATAL_ERROR "unveil: ${what} not found; install the Debian package "
                        "'${package}' (scripts/setup.sh installs everything).")
  endif()
endfunction()

find_package(Eigen3 3.4 QUIET NO_MODULE)
unveil_require(Eigen3_FOUND "Eigen 3.4" libeigen3-dev)
find_package(VISP QUIET COMPONENTS core visual_features vs robot vision)
unveil_require(VISP_FOUND "ViSP (core visual_features vs robot vision)" libvisp-dev)
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs calib3d)
unveil_require(OpenCV_FOUND "OpenCV" libopencv-dev)
find_package(PCL 1.13 QUIET COMPONENTS common io filters kdtree)
unveil_require(PCL_FOUND "PCL 1.13" libpcl-dev)
find_package(Bullet QUIET)
unveil_require(BULLET_FOUND "Bullet" libbullet-dev)
find_package(PkgConfig QUIET)
unveil_require(PKG_CONFIG_FOUND "pkg-config" pkg-config)
# Debian's LCM 1.3.1 ships no CMake package: pkg-config and lcm-gen instead.
pkg_check_modules(LCM QUIET IMPORTED_TARGET lcm)
unveil_require(LCM_FOUND "LCM (lcm.pc)" "liblcm-dev libglib2.0-dev")
find_program(LCM_GEN lcm-gen)
unveil_require(LCM_GEN "lcm-gen" liblcm-bin)
pkg_get_variable(LCM_JAR lcm-java classpath)
if(NOT LCM_JAR OR NOT EXISTS "${LCM_JAR}")
  set(LCM_JAR /usr/share/java/lcm.jar)
endif()
if(NOT EXISTS "${LCM_JAR}")
  unset(LCM_JAR)
endif()
unveil_require(LCM_JAR "lcm.jar (LCM's Java library)" liblcm-java)
find_package(Java QUIET COMPONENTS Development)
unveil_require(Java_JAVAC_EXECUTABLE "a Java compiler (javac)" default-jdk-headless)
include(UseJava)
find_package(CLI11 QUIET CONFIG)
unveil_require(CLI11_FOUND "CLI11" libcli11-dev)
find_package(yaml-cpp QUIET)
unveil_require(yaml-cpp_FOUND "yaml-cpp" libyaml-cpp-dev)
find_package(nlohmann_json 3.10 QUIET)
unveil_require(nlohmann_json_FOUND "nlohmann-json 3.10+" nlohmann-json3-dev)
find_package(Threads REQUIRED)
# Plant meshes: assimp reads them, stb_image their textures, Embree renders them.
find_package(assimp 5.2 QUIET CONFIG)
unveil_require(assimp_FOUND "assimp 5.2" libassimp-dev)
find_package(embree 3.13 QUIET CONFIG)
unveil_require(embree_FOUND "Embree 3.13" libembree-dev)
pkg_check_modules(STB QUIET IMPORTED_TARGET stb)
unveil_require(STB_FOUND "stb (stb.pc)" libstb-dev)
# Collision queries of the simulated robot against the scene (sim/collision).
find_package(fcl 0.7 QUIET CONFIG)
unveil_require(fcl_FOUND "FCL 0.7" libfcl-dev)
# OctoMap: the benchmark that compares the safety filter's own map with it.
find_package(octomap 1.9 QUIET CONFIG)
unveil_require(octomap_FOUND "OctoMap 1.9" liboctomap-dev)
message(STATUS "unveil: ViSP ${VISP_VERSION}, OpenCV ${OpenCV_VERSION}, PCL ${PCL_VERSION}, "
               "Bullet, LCM ${LCM_VERSION}, Eigen ${Eigen3_VERSION}")

# Bullet's imported headers as a target, so consumers only link it.
add_library(unveil_bullet INTERFACE)
target_include_directories(unveil_bullet SYSTEM INTERFACE ${BULLET_INCLUDE_DIRS})
target_link_libraries(unveil_bullet INTERFACE ${BULLET_LIBRARIES})

add_library(unveil_warnings INTERFACE)
target_compile_options(unveil_warnings INTERFACE -Wall -Wextra -Wpedantic)

add_subdirectory(lcm_types) # lcm-gen: message types
add_subdirectory(lib)      # libunveil: the product (controller, perception, LCM translators)
add_subdirectory(sim)      # the simulator (unveil_sim), its studies (unveil_study), its LCM node (unveil_sim_node)
add_subdirectory(app)      # thin executables -> build/bin/
add_subdirectory(scripts)  # plotting script, copied next to the executables

# The layering, checked at configure time: the product links no simulator,
# and the simulator and its studies link no LCM.
function(unveil_check_no_link target)
  set(seen "")
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue current)
    if(current IN_LIST seen OR NOT TARGET ${current})
      continue()
    endif()
    list(APPEND seen ${current})
    if(current IN_LIST ARGN)
      message(FATAL_ERROR "unveil: ${target} links ${current}, which it must not (see sim/CMakeLists.txt)")
    endif()
    get_target_property(type ${current} TYPE)
    set(links "")
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(direct ${current} LINK_LIBRARIES)
      if(direct)
        list(APPEND links ${direct})
      endif()
    endif()
    get_target_property(interface ${current} INTERFACE_LINK_LIBRARIES)
    if(interface)
      list(APPEND links ${interface})
    endif()
    foreach(link IN LISTS links)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" link "${link}")
      list(APPEND queue ${link})
    endforeach()
  endwhile()
endfunction()
unveil_check_no_link(unveil_sim unveil_lcm PkgConfig::LCM)
unveil_check_no_link(unveil_study unveil_lcm PkgConfig::LCM)
unveil_check_no_link(unveil_servo unveil_sim unveil_bullet)
unveil_check_no_link(unveil_replay unveil_sim unveil_bullet)

if(UNVEIL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
