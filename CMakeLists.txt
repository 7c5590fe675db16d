cmake_minimum_required(VERSION 3.22)
project(dualpick VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(DUALPICK_WERROR "Treat warnings as errors" OFF)
option(DUALPICK_BUILD_TESTS "Build the GoogleTest suite" ON)

# Warnings for the project's own targets only (not for third-party headers).
add_library(dualpick_warnings INTERFACE)
target_compile_options(dualpick_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                                   $<$<BOOL:${DUALPICK_WERROR}>:-Werror>)

# scripts/test.sh --sanitize: AddressSanitizer and UndefinedBehaviorSanitizer over all of the
# project's code (Debian's libraries stay uninstrumented); any report ends the test that made it.
option(DUALPICK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(DUALPICK_SANITIZE)
  # GCC's flow analysis sees the sanitizers' checks as uninitialised reads in libstdc++ (std::regex).
  # Eigen stops trusting malloc's alignment under ASan; Debian's PCL, built without it, allocates
  # clouds with plain malloc, which our code would then free as Eigen's own: keep the ABI.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                      $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized> -DEIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=address,undefined)
endif()

# scripts/fuzz.sh: libFuzzer targets (tests/fuzz) over the parsers, built with clang, the
# sanitizers on. Without it the same targets build as replay tools that ctest runs over the
# committed corpus, so every input the fuzzers kept is a regression test of the normal build.
option(DUALPICK_FUZZ "Build the libFuzzer targets (clang; implies DUALPICK_SANITIZE)" OFF)
if(DUALPICK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DUALPICK_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
                        "-DCMAKE_C_COMPILER=clang, as scripts/fuzz.sh does")
  endif()
  if(NOT DUALPICK_SANITIZE)
    message(FATAL_ERROR "DUALPICK_FUZZ needs DUALPICK_SANITIZE=ON: a fuzzer without ASan misses most memory errors")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(mujoco REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)

# ROS 1 from Debian (ros-core-dev, sensor/trajectory msgs, tf2_ros, message_filters) for the
# real-robot backend: on when found. Found through pkg-config, which needs none of catkin's
# Python (catkin's CMake config runs python3 and needs PYTHON_EXECUTABLE=/usr/bin/python3).
pkg_check_modules(ROS1 QUIET IMPORTED_TARGET roscpp sensor_msgs trajectory_msgs tf2_ros message_filters)
option(DUALPICK_WITH_ROS "Build the ROS 1 robot backend (hardware::RosRobot)" ${ROS1_FOUND})
if(DUALPICK_WITH_ROS AND NOT ROS1_FOUND)
  message(FATAL_ERROR "DUALPICK_WITH_ROS is on but roscpp, sensor_msgs, trajectory_msgs, tf2_ros or message_filters "
                      "was not found (scripts/setup.sh installs them); configure with -DDUALPICK_WITH_ROS=OFF to build without")
endif()
message(STATUS "dualpick: ROS 1 backend ${DUALPICK_WITH_ROS}")

# Where the project's models live; the binaries also accept --models to override.
set(DUALPICK_MODELS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/models")
# Reference data outside the project (tests that use it skip when it is absent).
get_filename_component(DUALPICK_ASSETS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/assets" ABSOLUTE)

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(hardware)
add_subdirectory(eval)

if(DUALPICK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
