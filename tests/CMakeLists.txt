# One folder per component; a folder is picked up as soon as it has a CMakeLists.txt.
file(MAKE_DIRECTORY "${PROJECT_BINARY_DIR}/test_tmp")
foreach(component core voronoi hybrid_astar smoother teb goal_aligner hal planner tools)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt")
    add_subdirectory(${component})
  endif()
endforeach()

# Consumer tests: build a standalone project against rteb, installed (find_package) and as a
# subdirectory. They rebuild rteb's libraries, so they carry the label "consumer" and the
# sanitizer pass of scripts/test.sh skips them.
if(RTEB_INSTALL)
  add_test(NAME consumer.find_package
    COMMAND ${CMAKE_COMMAND}
      -DMODE=find_package
      -DRTEB_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DRTEB_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer/find_package
      -DCONFIG=$<CONFIG>
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
  set_tests_properties(consumer.find_package PROPERTIES LABELS consumer TIMEOUT 900)
endif()
add_test(NAME consumer.add_subdirectory
  COMMAND ${CMAKE_COMMAND}
    -DMODE=add_subdirectory
    -DRTEB_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DRTEB_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer/add_subdirectory
    -DCONFIG=$<CONFIG>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(consumer.add_subdirectory PROPERTIES LABELS consumer TIMEOUT 1800)
