# A standalone project that uses rteb the way a robot stack does. CONSUME_MODE is
# find_package (rteb installed, found through CMAKE_PREFIX_PATH) or add_subdirectory
# (rteb's sources at RTEB_SOURCE_DIR).
cmake_minimum_required(VERSION 3.16)
project(rteb_consumer LANGUAGES CXX)

set(CONSUME_MODE "find_package" CACHE STRING "find_package or add_subdirectory")
if(CONSUME_MODE STREQUAL "find_package")
  find_package(rteb 0.1 CONFIG REQUIRED COMPONENTS core voronoi hybrid_astar smoother teb goal_aligner hal planner)
else()
  add_subdirectory("${RTEB_SOURCE_DIR}" rteb)
endif()

add_executable(rteb_consumer main.cpp)
target_compile_features(rteb_consumer PRIVATE cxx_std_17)
target_link_libraries(rteb_consumer PRIVATE rteb::rteb)
