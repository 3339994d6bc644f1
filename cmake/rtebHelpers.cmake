# Helpers that give every rteb component the same shape (alias, include dirs, export name,
# visibility, export header), so that the components' CMakeLists stay a few lines each.

include(GenerateExportHeader)

# The list of component targets, in dependency order; used by the umbrella and the install.
set_property(GLOBAL PROPERTY RTEB_COMPONENTS "")

# rteb_add_component(NAME <name> [SOURCES src...] [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
#
# Creates the target rteb_<name>, aliased rteb::<name> and exported as rteb::<name>. Without
# SOURCES it is an INTERFACE (header-only) target. With SOURCES it is a library with hidden
# symbol visibility and a generated export header <rteb/<name>/export.hpp> defining
# RTEB_<NAME>_EXPORT.
function(rteb_add_component)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target rteb_${ARG_NAME})
  set(generated_include "${PROJECT_BINARY_DIR}/generated/include")
  if(ARG_SOURCES)
    add_library(${target} ${ARG_SOURCES})
    target_compile_features(${target} PUBLIC cxx_std_17)
    target_include_directories(${target} PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<BUILD_INTERFACE:${generated_include}>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    set_target_properties(${target} PROPERTIES
      CXX_VISIBILITY_PRESET hidden
      VISIBILITY_INLINES_HIDDEN ON
      POSITION_INDEPENDENT_CODE ON
      VERSION ${PROJECT_VERSION}
      SOVERSION ${PROJECT_VERSION_MAJOR})
    string(TOUPPER ${ARG_NAME} upper)
    generate_export_header(${target}
      BASE_NAME RTEB_${upper}
      EXPORT_FILE_NAME "${generated_include}/rteb/${ARG_NAME}/export.hpp")
  else()
    add_library(${target} INTERFACE)
    target_compile_features(${target} INTERFACE cxx_std_17)
    target_include_directories(${target} INTERFACE
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<BUILD_INTERFACE:${generated_include}>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC_DEPS})
  endif()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${ARG_NAME})
  add_library(rteb::${ARG_NAME} ALIAS ${target})
  set_property(GLOBAL APPEND PROPERTY RTEB_COMPONENTS ${ARG_NAME})
endfunction()

# rteb_add_test(NAME <name> SOURCES src... DEPS targets... [LABELS ...])
# A GoogleTest executable whose tests are discovered by ctest.
function(rteb_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${ARG_NAME} PRIVATE
    RTEB_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    RTEB_TEST_TMP_DIR="${PROJECT_BINARY_DIR}/test_tmp")
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  gtest_discover_tests(${ARG_NAME} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

# rteb_add_benchmark(NAME <name> SOURCES src... DEPS targets...)
function(rteb_add_benchmark)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  target_compile_definitions(${ARG_NAME} PRIVATE RTEB_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  set_target_properties(${ARG_NAME} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/benchmarks")
endfunction()
