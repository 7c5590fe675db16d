add_library(dualpick_core
  kinematics/robot_model.cc
  kinematics/forward_kinematics.cc
  kinematics/dynamics.cc
  geometry/transforms.cc
  robot/trajectory.cc
)
add_library(dualpick::core ALIAS dualpick_core)
target_include_directories(dualpick_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_include_directories(dualpick_core SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(dualpick_core PUBLIC Eigen3::Eigen PRIVATE ${urdfdom_LIBRARIES} dualpick_warnings)
target_compile_definitions(dualpick_core PUBLIC DUALPICK_MODELS_DIR="${DUALPICK_MODELS_DIR}")
