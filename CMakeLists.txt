cmake_minimum_required(VERSION 3.0.2)
project(g500_onshore)

# Pure Python package: no messages are generated (cola2_msgs classes are generated at run
# time from src/g500_onshore/interfaces/msg, or taken from an installed cola2_msgs).
find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

file(GLOB G500_SCRIPTS LIST_DIRECTORIES false ${CMAKE_CURRENT_SOURCE_DIR}/scripts/*)
catkin_install_python(PROGRAMS ${G500_SCRIPTS}
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY launch_xml config
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest QUIET)
  if(rostest_FOUND)
    file(GLOB G500_ROSTESTS ${CMAKE_CURRENT_SOURCE_DIR}/test/rostest/*.test)
    foreach(T ${G500_ROSTESTS})
      add_rostest(${T})
    endforeach()
  endif()
endif()
