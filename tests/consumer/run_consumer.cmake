# Builds and runs tests/consumer against rteb.
#   MODE=find_package: installs the rteb build tree into WORK_DIR/prefix, then configures the
#                      consumer with CMAKE_PREFIX_PATH pointing there.
#   MODE=add_subdirectory: configures the consumer with RTEB_SOURCE_DIR, so that it adds rteb's
#                      sources as a subdirectory.
cmake_minimum_required(VERSION 3.16)
foreach(var MODE RTEB_BUILD_DIR RTEB_SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_consumer.cmake: ${var} is not set")
  endif()
endforeach()
if(NOT CONFIG)
  set(CONFIG Release)
endif()

function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGV}")
  endif()
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(consumer_src "${RTEB_SOURCE_DIR}/tests/consumer")
set(consumer_build "${WORK_DIR}/build")

if(MODE STREQUAL "find_package")
  set(prefix "${WORK_DIR}/prefix")
  run(${CMAKE_COMMAND} --install "${RTEB_BUILD_DIR}" --prefix "${prefix}" --config ${CONFIG})
  foreach(f rtebConfig.cmake rtebConfigVersion.cmake rtebTargets.cmake)
    file(GLOB_RECURSE found "${prefix}/*/${f}")
    if(NOT found)
      message(FATAL_ERROR "install did not produce ${f}")
    endif()
  endforeach()
  run(${CMAKE_COMMAND} -S "${consumer_src}" -B "${consumer_build}"
      -DCMAKE_BUILD_TYPE=${CONFIG} -DCMAKE_PREFIX_PATH=${prefix} -DCONSUME_MODE=find_package)
elseif(MODE STREQUAL "add_subdirectory")
  run(${CMAKE_COMMAND} -S "${consumer_src}" -B "${consumer_build}"
      -DCMAKE_BUILD_TYPE=${CONFIG} -DCONSUME_MODE=add_subdirectory -DRTEB_SOURCE_DIR=${RTEB_SOURCE_DIR})
else()
  message(FATAL_ERROR "run_consumer.cmake: unknown MODE '${MODE}'")
endif()
run(${CMAKE_COMMAND} --build "${consumer_build}" --config ${CONFIG} --parallel 2)
run("${consumer_build}/rteb_consumer" "${RTEB_SOURCE_DIR}/data/maps/mrpb/track/map.yaml")
