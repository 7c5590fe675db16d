# The batch's result files (trial records, summary, report, plots, merge, regression): no robot,
# no simulation, so its tests build without the rest of the project.
add_library(dualpick_eval_run STATIC
  run/trial_record.cc
  run/shard.cc
  run/summary.cc
  run/plot.cc
  run/report.cc
  run/batch.cc
  run/regression.cc
  run/provenance.cc
  run/files.cc
  ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cc
)
# The commit every result file names (run/provenance.h): looked up on every build, the source
# rewritten only when it changes.
add_custom_target(dualpick_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/build_commit.cc
          -P ${PROJECT_SOURCE_DIR}/cmake/build_commit.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cc
  COMMENT "dualpick: the build's commit")
add_dependencies(dualpick_eval_run dualpick_build_commit)
target_include_directories(dualpick_eval_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dualpick_eval_run PUBLIC nlohmann_json::nlohmann_json PRIVATE spdlog::spdlog PNG::PNG
                                                dualpick_warnings)

# The READMEs' results tables from the result files: JSON only, tested without the rest.
add_library(dualpick_eval_results STATIC results/results_tables.cc)
target_include_directories(dualpick_eval_results PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dualpick_eval_results PUBLIC dualpick_eval_run PRIVATE nlohmann_json::nlohmann_json dualpick_warnings)

add_executable(dualpick
  main.cc
  commands/report.cc
  commands/demo.cc
  commands/bench.cc
  commands/bench_sim.cc
  commands/bench_ik.cc
  commands/bench_trajopt.cc
  commands/bench_collision.cc
  commands/bench_grasp_sampling.cc
  commands/bench_reach.cc
  commands/train_grasps.cc
  commands/grasp_learning_run.cc
  commands/bench_ral_table1.cc
  commands/trajopt_protocols.cc
  commands/bar_lift.cc
  commands/bench_grasp_transfer.cc
  commands/model.cc
  commands/objects.cc
  commands/auto_frame.cc
  commands/bench_auto_frame.cc
  commands/register.cc
  commands/train.cc
  commands/shape_space_from_files.cc
  commands/common.cc
  commands/run.cc
  commands/trial_world.cc
  commands/distractors.cc
  commands/bench_grasp_execution.cc
  commands/scenario.cc
  commands/robot_backends.cc
  commands/merge.cc
  commands/regress.cc
  commands/perception.cc
  commands/train_segmentation.cc
  commands/bench_perception.cc
)
target_link_libraries(dualpick PRIVATE dualpick_eval_run dualpick_eval_results)
target_include_directories(dualpick PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dualpick PRIVATE dualpick::sim dualpick::hardware dualpick::pipeline dualpick::perception dualpick::core CLI11::CLI11 nlohmann_json::nlohmann_json
                                       spdlog::spdlog yaml-cpp dualpick_warnings)
target_compile_definitions(dualpick PRIVATE DUALPICK_ASSETS_DIR="${DUALPICK_ASSETS_DIR}")
target_compile_definitions(dualpick PRIVATE DUALPICK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# bench ik compares against KDL (Debian liborocos-kdl-dev); linked to the program only.
find_package(orocos_kdl REQUIRED CONFIG)
target_include_directories(dualpick SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(dualpick PRIVATE ${orocos_kdl_LIBRARIES})
