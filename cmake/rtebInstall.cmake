# Install rules and the CMake package (rtebConfig.cmake, rtebConfigVersion.cmake,
# rtebTargets.cmake), plus the same package in the build tree.

include(CMakePackageConfigHelpers)

set(RTEB_CMAKE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/rteb")
get_property(rteb_components GLOBAL PROPERTY RTEB_COMPONENTS)
set(rteb_targets rteb_rteb)
foreach(component IN LISTS rteb_components)
  list(APPEND rteb_targets rteb_${component})
endforeach()

install(TARGETS ${rteb_targets}
  EXPORT rtebTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY "${PROJECT_BINARY_DIR}/generated/include/" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

install(EXPORT rtebTargets NAMESPACE rteb:: DESTINATION ${RTEB_CMAKE_INSTALL_DIR})
export(EXPORT rtebTargets NAMESPACE rteb:: FILE "${PROJECT_BINARY_DIR}/rtebTargets.cmake")

set(RTEB_CONFIG_COMPONENTS ${rteb_components})
configure_package_config_file(cmake/rtebConfig.cmake.in
  "${PROJECT_BINARY_DIR}/rtebConfig.cmake"
  INSTALL_DESTINATION ${RTEB_CMAKE_INSTALL_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/rtebConfigVersion.cmake"
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion)
install(FILES
  "${PROJECT_BINARY_DIR}/rtebConfig.cmake"
  "${PROJECT_BINARY_DIR}/rtebConfigVersion.cmake"
  DESTINATION ${RTEB_CMAKE_INSTALL_DIR})
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/rteb)
