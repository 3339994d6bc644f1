rteb_add_test(NAME rteb_hal_tests
  SOURCES nmea_test.cpp nmea_stream_reader_test.cpp geodesy_test.cpp rtk_gps_localizer_test.cpp
          simulated_drive_test.cpp simulated_gnss_receiver_test.cpp
  DEPS rteb::hal)

# The libFuzzer target needs clang; it is never part of the GCC build. scripts/fuzz.sh turns it on.
option(RTEB_BUILD_FUZZERS "Build the libFuzzer targets (clang only)" OFF)
if(RTEB_BUILD_FUZZERS)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_subdirectory(fuzz)
  else()
    message(WARNING "RTEB_BUILD_FUZZERS needs clang (libFuzzer); the fuzz targets are skipped")
  endif()
endif()
