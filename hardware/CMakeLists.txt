# The real-robot backend. The options and safety checks are plain C++ (always built, tested
# without ROS); RosRobot itself only when DUALPICK_WITH_ROS is on.
add_library(dualpick_hardware
  trajectory_safety.cc
  ros_robot_options.cc
)
add_library(dualpick::hardware ALIAS dualpick_hardware)
target_include_directories(dualpick_hardware PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(dualpick_hardware PUBLIC dualpick::core PRIVATE yaml-cpp dualpick_warnings)

if(DUALPICK_WITH_ROS)
  target_sources(dualpick_hardware PRIVATE ros_robot.cc ros_messages.cc)
  # ROS headers are third-party: no project warnings from them.
  target_include_directories(dualpick_hardware SYSTEM PRIVATE ${ROS1_INCLUDE_DIRS})
  target_link_libraries(dualpick_hardware PRIVATE PkgConfig::ROS1 Threads::Threads)
  target_compile_definitions(dualpick_hardware PUBLIC DUALPICK_WITH_ROS=1)
endif()
