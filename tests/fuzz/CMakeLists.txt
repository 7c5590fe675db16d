# Fuzz targets over every parser of outside input (fuzz_input.h holds their contract). With
# DUALPICK_FUZZ (scripts/fuzz.sh) they are libFuzzer binaries; otherwise replay tools. Either
# way ctest replays the committed corpus (corpus/<name>/, the crashes found kept there).
set(fuzz_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
add_custom_target(dualpick_fuzzers)

function(dualpick_fuzz name)  # ARGN: what the parser links
  add_executable(fuzz_${name} ${name}_fuzz.cc)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN} dualpick_warnings)
  if(DUALPICK_FUZZ)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set(replay -runs=0)  # run the corpus once, fuzz nothing
  else()
    target_sources(fuzz_${name} PRIVATE replay_main.cc)
    set(replay)
  endif()
  add_dependencies(dualpick_fuzzers fuzz_${name})
  add_test(NAME fuzz_corpus_${name} COMMAND fuzz_${name} ${replay} ${fuzz_corpus}/${name})
  set_tests_properties(fuzz_corpus_${name} PROPERTIES LABELS fuzz)
endfunction()

dualpick_fuzz(scenario dualpick::pipeline dualpick::sim dualpick::core)
target_sources(fuzz_scenario PRIVATE ${PROJECT_SOURCE_DIR}/eval/commands/scenario.cc
                                     ${PROJECT_SOURCE_DIR}/eval/commands/trajopt_protocols.cc)
target_include_directories(fuzz_scenario PRIVATE ${PROJECT_SOURCE_DIR}/eval)
dualpick_fuzz(sim_options dualpick::sim)
dualpick_fuzz(ros_robot_options dualpick::hardware)
dualpick_fuzz(mesh_obj dualpick::core)
dualpick_fuzz(mesh_stl dualpick::core)
dualpick_fuzz(mesh_ply dualpick::core)
dualpick_fuzz(pcd dualpick::core)
dualpick_fuzz(shape_space dualpick::core)
dualpick_fuzz(grasps dualpick::core)
dualpick_fuzz(instance dualpick::core)
dualpick_fuzz(trials dualpick_eval_run)
dualpick_fuzz(summary dualpick_eval_run)
dualpick_fuzz(shard dualpick_eval_run)
if(DUALPICK_WITH_ROS)
  dualpick_fuzz(ros_joint_state dualpick::hardware PkgConfig::ROS1)
  dualpick_fuzz(ros_image dualpick::hardware PkgConfig::ROS1)
endif()
