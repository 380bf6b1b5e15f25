# navigation: move_base-like stack (costmaps, NavFn, DWA, recoveries, move_base node).
# Included by the root CMakeLists.txt after catkin_package(). With CN_NAV_CORE_ONLY set,
# only the ROS-free core and its gtests are built (fast private builds).
set(CN_NAV_DIR ${CMAKE_CURRENT_LIST_DIR})
set(CN_NAV_ROOT ${CMAKE_CURRENT_LIST_DIR}/../..)

add_library(cn_navigation_core STATIC
  ${CN_NAV_DIR}/costmap.cpp
  ${CN_NAV_DIR}/footprint.cpp
  ${CN_NAV_DIR}/layers.cpp
  ${CN_NAV_DIR}/inflation.cpp
  ${CN_NAV_DIR}/keepout.cpp
  ${CN_NAV_DIR}/people_layer.cpp
  ${CN_NAV_DIR}/layered_costmap.cpp
  ${CN_NAV_DIR}/navfn.cpp
  ${CN_NAV_DIR}/navfn_path.cpp
  ${CN_NAV_DIR}/dwa.cpp
  ${CN_NAV_DIR}/dwa_rollout.cpp
  ${CN_NAV_DIR}/recovery.cpp
  ${CN_NAV_DIR}/goal_check.cpp
  ${CN_NAV_DIR}/move_base_core.cpp
  ${CN_NAV_DIR}/nav_config.cpp)
target_include_directories(cn_navigation_core PUBLIC ${CN_NAV_ROOT}/include)
set_target_properties(cn_navigation_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Micro-benchmarks of the cores (scripts/bench_navigation runs it).
add_executable(navigation_bench ${CN_NAV_DIR}/bench_core.cpp)
target_link_libraries(navigation_bench cn_navigation_core)

if(NOT CN_NAV_CORE_ONLY AND EXISTS ${CN_NAV_DIR}/ros/move_base_node.cpp)
  add_executable(move_base
    ${CN_NAV_DIR}/ros/move_base_node.cpp
    ${CN_NAV_DIR}/ros/costmap_ros.cpp
    ${CN_NAV_DIR}/ros/ros_backend.cpp
    ${CN_NAV_DIR}/ros/params.cpp)
  target_link_libraries(move_base cn_navigation_core ${catkin_LIBRARIES})
  # The people layer subscribes to coverage_nav/TrackArray: its header is generated first.
  add_dependencies(move_base ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
endif()

cn_install_targets(move_base navigation_bench)
cn_add_gtests(navigation cn_navigation_core)
