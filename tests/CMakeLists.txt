include(GoogleTest)

# Paths the test fixtures use; tests that need ../shared/assets skip when it is absent.
configure_file(test_paths.h.in ${CMAKE_CURRENT_BINARY_DIR}/dualpick_test_paths.h @ONLY)

function(dualpick_test name source)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main dualpick_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "MUJOCO_GL=osmesa")
endfunction()

# core
dualpick_test(robot_model_test core/kinematics/robot_model_test.cc dualpick::core)
dualpick_test(forward_kinematics_test core/kinematics/forward_kinematics_test.cc dualpick::core)
dualpick_test(dynamics_test core/kinematics/dynamics_test.cc dualpick::core)
dualpick_test(transforms_test core/geometry/transforms_test.cc dualpick::core)

# sim
dualpick_test(mujoco_robot_test sim/mujoco_robot_test.cc dualpick::sim)
dualpick_test(mujoco_errors_test sim/mujoco_errors_test.cc dualpick::sim)
dualpick_test(sim_options_test sim/sim_options_test.cc dualpick::sim)
dualpick_test(mjcf_writer_test sim/mjcf_writer_test.cc dualpick::sim)
dualpick_test(joint_trajectory_test robot/joint_trajectory_test.cc dualpick::core)
dualpick_test(sim_kinect_test sim/sim_kinect_test.cc dualpick::sim)
dualpick_test(offscreen_context_test sim/offscreen_context_test.cc dualpick::sim PkgConfig::OSMESA)
dualpick_test(kinect_noise_test sim/kinect_noise_test.cc dualpick::sim)
dualpick_test(image_io_test sim/image_io_test.cc dualpick::sim)

dualpick_test(object_mjcf_test sim/object_mjcf_test.cc dualpick::sim)
dualpick_test(floating_hand_test sim/floating_hand_test.cc dualpick::sim)
dualpick_test(mesh_import_test core/objects/mesh_import_test.cc dualpick::sim)
dualpick_test(convex_decomposition_test core/objects/convex_decomposition_test.cc dualpick::core)

# the program
add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input_test.sh
                                    $<TARGET_FILE:dualpick> ${DUALPICK_MODELS_DIR}/centauro/centauro_upper_body.urdf)
set_tests_properties(cli_bad_input PROPERTIES ENVIRONMENT "MUJOCO_GL=osmesa")
dualpick_test(categories_test core/objects/categories_test.cc dualpick::core)
dualpick_test(primitives_test core/objects/primitives_test.cc dualpick::core)
dualpick_test(spray_bottle_test core/objects/spray_bottle_test.cc dualpick::sim)
dualpick_test(triangle_mesh_test core/objects/triangle_mesh_test.cc dualpick::core)
dualpick_test(sdf_test core/objects/sdf_test.cc dualpick::core)
dualpick_test(ray_cast_test core/objects/ray_cast_test.cc dualpick::core)
dualpick_test(training_clouds_test core/objects/training_clouds_test.cc dualpick::core)
dualpick_test(partial_cloud_test sim/partial_cloud_test.cc dualpick::sim)
dualpick_test(generated_objects_test sim/generated_objects_test.cc dualpick::sim)
add_test(NAME cli_objects COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/objects_test.sh $<TARGET_FILE:dualpick> ${DUALPICK_ASSETS_DIR})
set_tests_properties(cli_objects PROPERTIES ENVIRONMENT "MUJOCO_GL=osmesa")
add_test(NAME cli_train_grasps COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/train_grasps_test.sh $<TARGET_FILE:dualpick> ${DUALPICK_MODELS_DIR})
set_tests_properties(cli_train_grasps PROPERTIES ENVIRONMENT "MUJOCO_GL=osmesa")
add_test(NAME cli_bench_reach COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_reach_test.sh $<TARGET_FILE:dualpick>)
set_tests_properties(cli_bench_reach PROPERTIES ENVIRONMENT "MUJOCO_GL=osmesa")
dualpick_test(inverse_kinematics_test core/kinematics/inverse_kinematics_test.cc dualpick::core)
dualpick_test(collision_checker_test core/collision/collision_checker_test.cc dualpick::core)
dualpick_test(costs_test core/planning/costs_test.cc dualpick::core)
dualpick_test(planner_test core/planning/planner_test.cc dualpick::core)
dualpick_test(stomp_new_test core/planning/stomp_new_test.cc dualpick::core)
dualpick_test(ompl_planners_test core/planning/ompl_planners_test.cc dualpick::core)
dualpick_test(stomp_test core/planning/stomp_test.cc dualpick::core)
dualpick_test(gaussian_kernel_test core/shape/gaussian_kernel_test.cc dualpick::core)
dualpick_test(cpd_test core/shape/cpd_test.cc dualpick::core)
dualpick_test(deformation_field_test core/shape/deformation_field_test.cc dualpick::core)
dualpick_test(pca_em_test core/shape/pca_em_test.cc dualpick::core)
dualpick_test(registration_test core/shape/registration_test.cc dualpick::core)
dualpick_test(bar_refinement_test core/shape/bar_refinement_test.cc dualpick::core)
dualpick_test(shape_space_test core/shape/shape_space_test.cc dualpick::core)
dualpick_test(object_detector_test core/pipeline/object_detector_test.cc dualpick::pipeline)
dualpick_test(shape_training_test core/shape/shape_training_test.cc dualpick::core)
dualpick_test(shape_space_io_test core/shape/shape_space_io_test.cc dualpick::core nlohmann_json::nlohmann_json)
dualpick_test(grasp_file_test core/shape/grasp_file_test.cc dualpick::core)

# hardware: the options and safety checks need no ROS; RosRobot runs against the fake robot
# node on a private loopback master that with_rosmaster.sh starts (no other set-up needed).
dualpick_test(trajectory_safety_test hardware/trajectory_safety_test.cc dualpick::hardware)
dualpick_test(ros_robot_options_test hardware/ros_robot_options_test.cc dualpick::hardware dualpick::sim)
target_compile_definitions(ros_robot_options_test PRIVATE DUALPICK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(DUALPICK_WITH_ROS)
  add_executable(fake_robot hardware/fake_robot.cc)
  target_include_directories(fake_robot SYSTEM PRIVATE ${ROS1_INCLUDE_DIRS})
  target_link_libraries(fake_robot PRIVATE dualpick::hardware dualpick::sim dualpick::core PkgConfig::ROS1 CLI11::CLI11
                                           Threads::Threads dualpick_warnings)
  add_executable(ros_robot_test hardware/ros_robot_test.cc)
  target_include_directories(ros_robot_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
  target_link_libraries(ros_robot_test PRIVATE dualpick::hardware dualpick::sim GTest::gtest GTest::gtest_main
                                               dualpick_warnings)
  target_compile_definitions(ros_robot_test PRIVATE FAKE_ROBOT_PATH="$<TARGET_FILE:fake_robot>")
  add_dependencies(ros_robot_test fake_robot)
  dualpick_test(ros_messages_test hardware/ros_messages_test.cc dualpick::hardware PkgConfig::ROS1)
  set(with_master bash ${CMAKE_CURRENT_SOURCE_DIR}/hardware/with_rosmaster.sh)
  add_test(NAME ros_robot COMMAND ${with_master} $<TARGET_FILE:ros_robot_test>)
  add_test(NAME cli_demo_ros COMMAND ${with_master} bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/demo_ros_test.sh
                                     $<TARGET_FILE:dualpick> $<TARGET_FILE:fake_robot>)
  add_test(NAME cli_run_ros COMMAND ${with_master} bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_ros_test.sh
                                    $<TARGET_FILE:dualpick> $<TARGET_FILE:fake_robot>)
  set_tests_properties(ros_robot cli_demo_ros cli_run_ros PROPERTIES ENVIRONMENT "MUJOCO_GL=osmesa" TIMEOUT 300)
endif()

# eval/run: the batch's result files (no robot, no simulation)
dualpick_test(trial_record_test eval/run/trial_record_test.cc dualpick_eval_run)
dualpick_test(shard_test eval/run/shard_test.cc dualpick_eval_run)
dualpick_test(summary_test eval/run/summary_test.cc dualpick_eval_run)
dualpick_test(plot_test eval/run/plot_test.cc dualpick_eval_run)
dualpick_test(report_test eval/run/report_test.cc dualpick_eval_run)
dualpick_test(batch_test eval/run/batch_test.cc dualpick_eval_run)
dualpick_test(regression_test eval/run/regression_test.cc dualpick_eval_run)
dualpick_test(provenance_test eval/run/provenance_test.cc dualpick_eval_run)
dualpick_test(results_tables_test eval/results/results_tables_test.cc dualpick_eval_results)
# eval/commands: the program's pieces that need neither a robot nor a file
dualpick_test(distractors_test eval/commands/distractors_test.cc dualpick::sim)
target_sources(distractors_test PRIVATE ${PROJECT_SOURCE_DIR}/eval/commands/distractors.cc)
target_include_directories(distractors_test PRIVATE ${PROJECT_SOURCE_DIR}/eval)
# The published tables are what the committed results give (no benchmark runs here).
add_test(NAME readme_results_current COMMAND $<TARGET_FILE:dualpick> report readme --check --root ${PROJECT_SOURCE_DIR})
add_test(NAME cli_merge_regress COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/merge_regress_test.sh $<TARGET_FILE:dualpick>)
set_tests_properties(cli_merge_regress PROPERTIES ENVIRONMENT "MUJOCO_GL=osmesa")
# Three scripts, so that ctest -j runs them side by side.
add_test(NAME cli_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_test.sh $<TARGET_FILE:dualpick> ${PROJECT_SOURCE_DIR})
add_test(NAME cli_video COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/video_test.sh $<TARGET_FILE:dualpick>)
add_test(NAME cli_run_scenarios COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_scenarios_test.sh
                                        $<TARGET_FILE:dualpick> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_run cli_video cli_run_scenarios PROPERTIES ENVIRONMENT "MUJOCO_GL=osmesa" TIMEOUT 300)
add_test(NAME cli_regress_baseline COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/regress_baseline_test.sh
                                           $<TARGET_FILE:dualpick> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_regress_baseline PROPERTIES ENVIRONMENT "MUJOCO_GL=osmesa" TIMEOUT 600)
# perception
dualpick_test(labels_test core/perception/labels_test.cc dualpick::perception)
dualpick_test(dominant_object_test core/perception/dominant_object_test.cc dualpick::perception)
dualpick_test(object_cloud_test core/perception/object_cloud_test.cc dualpick::perception)
dualpick_test(pose_estimation_test core/perception/pose_estimation_test.cc dualpick::perception)
dualpick_test(free_space_test core/perception/free_space_test.cc dualpick::perception)
dualpick_test(scene_obstacles_test core/perception/scene_obstacles_test.cc dualpick::perception)
dualpick_test(template_yaw_test core/perception/template_yaw_test.cc dualpick::perception)
dualpick_test(segmentation_training_test core/perception/segmentation_training_test.cc dualpick::perception)
dualpick_test(segmenter_test core/perception/segmenter_test.cc dualpick::perception dualpick::sim)
dualpick_test(scene_generator_test sim/scene_generator_test.cc dualpick::sim)
dualpick_test(pick_pipeline_test core/pipeline/pick_pipeline_test.cc dualpick::pipeline dualpick::sim)
# Scale-out as users run it: a private single-node Slurm (root and Debian's slurm-wlm needed,
# else skipped) and GNU parallel, each checked against one local run.
add_test(NAME cli_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/slurm_test.sh $<TARGET_FILE:dualpick> ${PROJECT_SOURCE_DIR})
add_test(NAME cli_parallel COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/parallel_test.sh $<TARGET_FILE:dualpick> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_slurm cli_parallel PROPERTIES ENVIRONMENT "MUJOCO_GL=osmesa" SKIP_RETURN_CODE 77 TIMEOUT 900)

add_subdirectory(fuzz)
