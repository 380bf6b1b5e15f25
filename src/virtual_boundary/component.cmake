# virtual_boundary: the coverage area's edges raycast into /scan_bounded, /points_2d_bounded.
find_package(PCL 1.10 REQUIRED COMPONENTS common)
find_package(Eigen3 REQUIRED)

add_library(coverage_nav_virtual_boundary src/virtual_boundary/virtual_boundary.cpp)
target_include_directories(coverage_nav_virtual_boundary SYSTEM PUBLIC ${PCL_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(coverage_nav_virtual_boundary coverage_nav_scan)

add_executable(virtual_boundary src/virtual_boundary/virtual_boundary_node.cpp)
target_link_libraries(virtual_boundary coverage_nav_virtual_boundary coverage_nav_cloud_filter ${catkin_LIBRARIES})
add_dependencies(virtual_boundary ${catkin_EXPORTED_TARGETS})

# The benchmark times both nodes' work, so it is declared here, where both libraries exist.
add_executable(cloud_filter_bench src/cloud_filter/bench_cloud_filter.cpp)
target_link_libraries(cloud_filter_bench coverage_nav_virtual_boundary coverage_nav_cloud_filter coverage_nav_synthetic_lidar)

cn_install_targets(virtual_boundary cloud_filter_bench coverage_nav_virtual_boundary)
cn_add_gtests(virtual_boundary coverage_nav_virtual_boundary)
