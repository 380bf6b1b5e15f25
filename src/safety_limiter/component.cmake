# safety_limiter: the priority mux and protective fields between every controller and the
# base's /cmd_vel (issue 20). ROS-free core + thin roscpp node + benchmark + gtests.
find_package(Eigen3 REQUIRED)

add_library(coverage_nav_safety_limiter src/safety_limiter/safety_limiter.cpp)
target_include_directories(coverage_nav_safety_limiter SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS})
target_include_directories(coverage_nav_safety_limiter PUBLIC ${CMAKE_CURRENT_LIST_DIR}/../../include)

add_executable(safety_limiter src/safety_limiter/safety_limiter_node.cpp)
target_link_libraries(safety_limiter coverage_nav_safety_limiter ${catkin_LIBRARIES})
# The node publishes coverage_nav/SafetyState: its header is generated first.
add_dependencies(safety_limiter ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

# ms per scan evaluation for 512- and 2048-beam scans, one JSON line (target <= 1 ms).
add_executable(safety_limiter_bench src/safety_limiter/bench_safety_limiter.cpp)
target_link_libraries(safety_limiter_bench coverage_nav_safety_limiter)

cn_install_targets(safety_limiter safety_limiter_bench coverage_nav_safety_limiter)
cn_add_gtests(safety_limiter coverage_nav_safety_limiter)
