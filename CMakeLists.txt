cmake_minimum_required(VERSION 3.16)
project(coverage_nav)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(CN_MSG_DEPS std_msgs geometry_msgs nav_msgs sensor_msgs actionlib_msgs)
find_package(catkin REQUIRED COMPONENTS
  roscpp rospy message_generation ${CN_MSG_DEPS}
  std_srvs actionlib move_base_msgs tf2 tf2_ros tf2_geometry_msgs tf2_sensor_msgs
  pcl_conversions rosgraph_msgs)

catkin_python_setup()

add_message_files(FILES SafetyState.msg Track.msg TrackArray.msg)
add_service_files(FILES PlanCoverage.srv Teleport.srv)
add_action_files(FILES CoverageMission.action)
generate_messages(DEPENDENCIES ${CN_MSG_DEPS})

catkin_package(
  INCLUDE_DIRS include
  CATKIN_DEPENDS message_runtime roscpp rospy ${CN_MSG_DEPS})

include_directories(include ${catkin_INCLUDE_DIRS})

# gtests, one layout: test/cpp/<component>/test_<part>.cpp becomes the target
# test_<component>_<part> (test_<component> when the part is the component), linked with LIBS.
function(cn_add_gtests component)
  if(NOT CATKIN_ENABLE_TESTING)
    return()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/cpp/${component}/test_*.cpp)
  list(SORT sources)
  foreach(source IN LISTS sources)
    get_filename_component(part ${source} NAME_WE)
    string(REGEX REPLACE "^test_" "" part ${part})
    if(part STREQUAL component)
      set(target test_${component})
    else()
      set(target test_${component}_${part})
    endif()
    catkin_add_gtest(${target} ${source})
    if(TARGET ${target})
      target_link_libraries(${target} ${ARGN} gtest_main)
    endif()
  endforeach()
endfunction()

# Installs a component's executables and shared libraries (static ones are linked into
# them); names a component may leave unbuilt (move_base without its ROS sources) are skipped.
function(cn_install_targets)
  foreach(target IN LISTS ARGN)
    if(NOT TARGET ${target})
      continue()
    endif()
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "STATIC_LIBRARY")
      continue()
    endif()
    install(TARGETS ${target}
      ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
      LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
      RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  endforeach()
endfunction()

# C++ components: each folder src/<component>/ brings its own targets in component.cmake.
# CONFIGURE_DEPENDS re-runs CMake when a component appears or goes.
file(GLOB CN_COMPONENTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*/component.cmake)
list(SORT CN_COMPONENTS)
foreach(component_file IN LISTS CN_COMPONENTS)
  include(${component_file})
endforeach()

# Install space: the Python nodes and tools (all of scripts/, Python 3), what they and the
# launch files load (launch/, config/, maps/ with the world files, models/ with the shipped
# policy) and the public headers. msg/srv/action and the generated code are installed by
# generate_messages(), the Python package by catkin_python_setup(), package.xml by catkin.
file(GLOB CN_SCRIPTS LIST_DIRECTORIES false CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/*)
# install(PROGRAMS), not catkin_install_python: that one also writes devel-space relays with
# a #!/usr/bin/python3 shebang, which roslaunch finds before scripts/ and which run without the
# venv's packages (torch, py_trees: the coordinator and rl_controller died on import). The
# scripts' own `#!/usr/bin/env python3` takes the python of the sourced environment.
install(PROGRAMS ${CN_SCRIPTS} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch config maps models DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})   # rviz/coverage.rviz (rviz itself is no dependency)
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
