# SLAM (issue 22): a Karto / slam_toolbox-like graph SLAM. A ROS-free core (cn_slam_core:
# correlative scan matching, pose graph, loop closure, occupancy mapping, the Slam facade),
# a thin `slam` node, a benchmark and gtests. Included by the root CMakeLists.txt.
find_package(Eigen3 REQUIRED)
set(CN_SLAM_DIR ${CMAKE_CURRENT_LIST_DIR})

add_library(cn_slam_core STATIC
  ${CN_SLAM_DIR}/scan_preparation.cpp
  ${CN_SLAM_DIR}/likelihood_grid.cpp
  ${CN_SLAM_DIR}/branch_and_bound.cpp
  ${CN_SLAM_DIR}/match_refinement.cpp
  ${CN_SLAM_DIR}/scan_matcher.cpp
  ${CN_SLAM_DIR}/pose_graph.cpp
  ${CN_SLAM_DIR}/keyframe_policy.cpp
  ${CN_SLAM_DIR}/loop_closure.cpp
  ${CN_SLAM_DIR}/occupancy_mapper.cpp
  ${CN_SLAM_DIR}/slam_params.cpp
  ${CN_SLAM_DIR}/slam.cpp)
target_include_directories(cn_slam_core PUBLIC ${CN_SLAM_DIR}/../../include ${EIGEN3_INCLUDE_DIR})
# Pose algebra, RangeScan and GridGeometry are the localizer's (ROS-free too).
target_link_libraries(cn_slam_core cn_localizer_core)

# Synthetic drives (on the localizer's synthetic worlds) for the tests and the benchmark.
add_library(cn_slam_testing STATIC ${CN_SLAM_DIR}/testing/slam_drive.cpp)
target_link_libraries(cn_slam_testing cn_slam_core cn_localizer_testing)

add_executable(slam_bench ${CN_SLAM_DIR}/bench/bench_main.cpp)
target_link_libraries(slam_bench cn_slam_testing)

if(DEFINED CATKIN_DEVEL_PREFIX)
  find_package(Threads REQUIRED)
  add_executable(slam ${CN_SLAM_DIR}/ros/slam_node.cpp ${CN_SLAM_DIR}/ros/conversions.cpp
                      ${CN_SLAM_DIR}/ros/node_params.cpp)
  target_link_libraries(slam cn_slam_core cn_localizer_ros ${catkin_LIBRARIES} Threads::Threads)
  add_dependencies(slam ${catkin_EXPORTED_TARGETS})
endif()

cn_install_targets(slam slam_bench)
cn_add_gtests(slam cn_slam_testing)
