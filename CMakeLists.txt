cmake_minimum_required(VERSION 3.16)

# The version is declared here once; include/rteb/version.hpp is generated from it.
project(rteb VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Resilient Timed Elastic Band local planner for car-like robots")

if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(RTEB_IS_TOP_LEVEL ON)
else()
  set(RTEB_IS_TOP_LEVEL OFF)
endif()

option(RTEB_BUILD_TESTS "Build the GoogleTest suite" ${RTEB_IS_TOP_LEVEL})
option(RTEB_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ${RTEB_IS_TOP_LEVEL})
option(RTEB_BUILD_EXAMPLES "Build the examples" ${RTEB_IS_TOP_LEVEL})
option(RTEB_BUILD_TOOLS "Build the command-line tools (simulator, evaluation)" ${RTEB_IS_TOP_LEVEL})
option(RTEB_INSTALL "Generate the install rules and the CMake package" ${RTEB_IS_TOP_LEVEL})
option(RTEB_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(RTEB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(RTEB_IS_TOP_LEVEL)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(rtebHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.0 REQUIRED)
find_package(yaml-cpp REQUIRED)

if(RTEB_IS_TOP_LEVEL AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wall -Wextra -Wpedantic)
  if(RTEB_WARNINGS_AS_ERRORS)
    add_compile_options(-Werror)
  endif()
endif()

if(RTEB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

configure_file(cmake/version.hpp.in
               "${CMAKE_CURRENT_BINARY_DIR}/generated/include/rteb/version.hpp" @ONLY)

add_subdirectory(src)

# The tests need the tools' simulation library.
if(RTEB_BUILD_TESTS AND NOT RTEB_BUILD_TOOLS)
  message(STATUS "rteb: RTEB_BUILD_TESTS needs the tools; turning RTEB_BUILD_TOOLS on")
  set(RTEB_BUILD_TOOLS ON)
endif()
if(RTEB_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(RTEB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(RTEB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
if(RTEB_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(RTEB_INSTALL)
  include(rtebInstall)
endif()
