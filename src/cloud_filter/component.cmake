# cloud_filter: the 3-D lidar cloud filtered into /scan, /points_2d and /points_obstacles.
# Only PCL's common module is needed: the stages are our own (see cloud_filter.h for why).
find_package(PCL 1.10 REQUIRED COMPONENTS common)
find_package(Eigen3 REQUIRED)

# Scan binning is shared with virtual_boundary.
add_library(coverage_nav_scan src/cloud_filter/scan_binner.cpp)
target_include_directories(coverage_nav_scan SYSTEM PUBLIC ${PCL_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

add_library(coverage_nav_cloud_filter
  src/cloud_filter/cloud_filter.cpp
  src/cloud_filter/ground_estimator.cpp
  src/cloud_filter/terrain_tracer.cpp
  src/cloud_filter/dropoff_detector.cpp
  src/cloud_filter/cloud_io.cpp)
target_include_directories(coverage_nav_cloud_filter SYSTEM PUBLIC ${PCL_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(coverage_nav_cloud_filter coverage_nav_scan ${PCL_COMMON_LIBRARIES} ${catkin_LIBRARIES})
add_dependencies(coverage_nav_cloud_filter ${catkin_EXPORTED_TARGETS})

# A raycast test scene for the gtests and the benchmark only (the simulator is Python).
add_library(coverage_nav_synthetic_lidar src/cloud_filter/synthetic_lidar.cpp)
target_include_directories(coverage_nav_synthetic_lidar SYSTEM PUBLIC ${PCL_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

add_executable(cloud_filter src/cloud_filter/cloud_filter_node.cpp)
target_link_libraries(cloud_filter coverage_nav_cloud_filter ${catkin_LIBRARIES})
add_dependencies(cloud_filter ${catkin_EXPORTED_TARGETS})

cn_install_targets(cloud_filter coverage_nav_cloud_filter coverage_nav_scan coverage_nav_synthetic_lidar)
cn_add_gtests(cloud_filter coverage_nav_cloud_filter coverage_nav_synthetic_lidar)
