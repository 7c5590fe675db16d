add_library(dualpick_core
  model_paths.cc
  planning/problem.cc
  planning/costs.cc
  planning/planner.cc
  planning/planners.cc
  planning/stomp_new.cc
  planning/stomp.cc
  planning/time_parametrisation.cc
  planning/ompl_planners.cc
  planning/checker_distance.cc
  kinematics/robot_model.cc
  kinematics/forward_kinematics.cc
  kinematics/dynamics.cc
  collision/collision_checker.cc
  kinematics/inverse_kinematics.cc
  kinematics/reach.cc
  geometry/transforms.cc
  robot/trajectory.cc
  objects/triangle_mesh.cc
  objects/sdf.cc
  objects/mesh_import.cc
  objects/ply_reader.cc
  objects/convex_decomposition.cc
  objects/categories.cc
  objects/object_io.cc
  objects/instance_builder.cc
  objects/watering_can.cc
  objects/drill.cc
  objects/spray_bottle.cc
  objects/primitives.cc
  objects/ray_cast.cc
  objects/training_clouds.cc
  objects/pcd_reader.cc
)
add_library(dualpick::core ALIAS dualpick_core)
target_include_directories(dualpick_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_include_directories(dualpick_core SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(dualpick_core PUBLIC Eigen3::Eigen PRIVATE ${urdfdom_LIBRARIES} nlohmann_json::nlohmann_json yaml-cpp dualpick_warnings)
target_compile_definitions(dualpick_core PUBLIC DUALPICK_MODELS_DIR="${DUALPICK_MODELS_DIR}")

# Mesh import (assimp), convex decomposition (Bullet's HACD) and convex hulls (qhull_r).
find_package(assimp REQUIRED CONFIG)
find_library(HACD_LIBRARY HACD REQUIRED)
find_path(HACD_INCLUDE_DIR HACD/hacdHACD.h PATHS /usr/include/bullet REQUIRED)
find_library(QHULL_R_LIBRARY qhull_r REQUIRED)
target_include_directories(dualpick_core SYSTEM PRIVATE ${HACD_INCLUDE_DIR})
target_link_libraries(dualpick_core PRIVATE assimp::assimp ${HACD_LIBRARY} ${QHULL_R_LIBRARY})

# Training clouds: PCL's VoxelGrid and PCD io, private (no PCL in public headers). Debian's PCL
# config pulls VTK 9.1, whose targets need MPI::MPI_C, so MPI must be found first.
find_package(MPI COMPONENTS C REQUIRED)
find_package(PCL REQUIRED COMPONENTS common filters io)
target_include_directories(dualpick_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(dualpick_core PRIVATE pcl_common pcl_filters pcl_io)

# Collision distances (FCL 0.7 with libccd and octomap), private.
find_package(fcl REQUIRED)
target_link_libraries(dualpick_core PRIVATE fcl)

# OMPL 1.5 (Debian): the sampling-based peers of STOMP-New, private.
find_package(ompl REQUIRED)
target_include_directories(dualpick_core SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(dualpick_core PRIVATE ${OMPL_LIBRARIES})

# Shape space (RA-L 2018): Gaussian kernels, CPD (non-rigid, rigid), deformation fields and their
# inverse (Eq. 11), PCA-EM, the shape-space model and latent registration. Eigen only.
target_sources(dualpick_core PRIVATE
  shape/gaussian_kernel.cc
  shape/deformation_field.cc
  shape/cpd.cc
  shape/pca_em.cc
  shape/shape_space.cc
  shape/registration.cc
  shape/frame_search.cc
  shape/bar_refinement.cc
  shape/shape_training.cc
  shape/shape_space_io.cc
  shape/grasp_file.cc
)

# Perception (D6.4 §3.2): the RefineNet-style segmentation network (libtorch, CPU), contours
# (OpenCV), the object cloud (PCL) and the initial pose. A library of its own so that only
# what segments links libtorch.
find_package(Torch REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(dualpick_perception
  perception/labels.cc
  perception/dataset.cc
  perception/segmenter.cc
  perception/segmentation_training.cc
  perception/dominant_object.cc
  perception/object_cloud.cc
  perception/pose_estimation.cc
  perception/template_yaw.cc
  perception/free_space.cc
  perception/scene_obstacles.cc
)
add_library(dualpick::perception ALIAS dualpick_perception)
target_include_directories(dualpick_perception PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_include_directories(dualpick_perception SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
target_link_libraries(dualpick_perception PUBLIC dualpick::core
                      PRIVATE ${TORCH_LIBRARIES} ${OpenCV_LIBS} pcl_common pcl_filters nlohmann_json::nlohmann_json
                              dualpick_warnings)

# The pick loop and its object detectors (tabletop; network: the segmenter above).
add_library(dualpick_pipeline pipeline/pick_pipeline.cc pipeline/object_detector.cc pipeline/tabletop_detector.cc
                              pipeline/network_detector.cc)
add_library(dualpick::pipeline ALIAS dualpick_pipeline)
target_link_libraries(dualpick_pipeline PUBLIC dualpick::core PRIVATE dualpick::perception dualpick_warnings)
