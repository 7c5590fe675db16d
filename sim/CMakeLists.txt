add_library(dualpick_sim
  mujoco_handles.cc
  mujoco_errors.cc
  robot_layout.cc
  mjcf_writer.cc
  sim_options.cc
  mujoco_robot.cc
  offscreen_context.cc
  kinect_noise.cc
  sim_kinect.cc
  image_io.cc
  video_recorder.cc
  object_mjcf.cc
  rest_check.cc
  partial_cloud.cc
  pick_check.cc
  floating_hand.cc
  grasp_learning.cc
  scene_generator.cc
)
add_library(dualpick::sim ALIAS dualpick_sim)
target_include_directories(dualpick_sim PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(dualpick_sim
  PUBLIC dualpick::core mujoco::mujoco
  PRIVATE PkgConfig::OSMESA PNG::PNG yaml-cpp spdlog::spdlog dualpick_warnings)
