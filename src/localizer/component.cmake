# Localizer (issue 7): an AMCL-like particle-filter localizer. ROS-free core libraries
# (pf/, map/, sensors/), a thin `localizer` node, a benchmark and gtests.
# Included by the root CMakeLists.txt after catkin_package().
find_package(Eigen3 REQUIRED)
set(CN_LOC_DIR ${CMAKE_CURRENT_LIST_DIR})

add_library(cn_localizer_core STATIC
  ${CN_LOC_DIR}/pf/kld.cpp
  ${CN_LOC_DIR}/pf/particle_filter.cpp
  ${CN_LOC_DIR}/pf/clustering.cpp
  ${CN_LOC_DIR}/pf/injection.cpp
  ${CN_LOC_DIR}/map/likelihood_field.cpp
  ${CN_LOC_DIR}/sensors/odom_motion_model.cpp
  ${CN_LOC_DIR}/sensors/laser_model.cpp
  ${CN_LOC_DIR}/initial_pose.cpp
  ${CN_LOC_DIR}/localizer.cpp
  ${CN_LOC_DIR}/amcl_params.cpp)
target_include_directories(cn_localizer_core PUBLIC ${CN_LOC_DIR}/../../include ${EIGEN3_INCLUDE_DIR})

# Synthetic maps, ray-cast scans and drifting odometry for the tests and the benchmark.
add_library(cn_localizer_testing STATIC ${CN_LOC_DIR}/testing/synthetic.cpp)
target_link_libraries(cn_localizer_testing cn_localizer_core)

add_executable(localizer_bench ${CN_LOC_DIR}/bench/bench_main.cpp)
target_link_libraries(localizer_bench cn_localizer_testing)

if(DEFINED CATKIN_DEVEL_PREFIX)
  # The pose and map message conversions, shared with the slam node (the same Pose2D).
  add_library(cn_localizer_ros STATIC ${CN_LOC_DIR}/ros/conversions.cpp)
  target_link_libraries(cn_localizer_ros cn_localizer_core ${catkin_LIBRARIES})
  add_dependencies(cn_localizer_ros ${catkin_EXPORTED_TARGETS})
  add_executable(localizer ${CN_LOC_DIR}/ros/localizer_node.cpp ${CN_LOC_DIR}/ros/node_params.cpp)
  target_link_libraries(localizer cn_localizer_ros ${catkin_LIBRARIES})
  add_dependencies(localizer ${catkin_EXPORTED_TARGETS})
endif()

cn_install_targets(localizer localizer_bench)
cn_add_gtests(localizer cn_localizer_testing)
