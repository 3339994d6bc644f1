# The libFuzzer target for the NMEA stream reader. Needs clang (libFuzzer); scripts/fuzz.sh
# configures a clang build with RTEB_BUILD_FUZZERS=ON and runs it. The hal sources are compiled
# into the fuzzer itself so that they carry the coverage instrumentation libFuzzer steers by.
get_target_property(rteb_hal_sources rteb_hal SOURCES)
get_target_property(rteb_hal_source_dir rteb_hal SOURCE_DIR)
list(TRANSFORM rteb_hal_sources PREPEND "${rteb_hal_source_dir}/")

set(rteb_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
add_executable(rteb_hal_nmea_fuzzer nmea_stream_fuzzer.cpp ${rteb_hal_sources})
target_include_directories(rteb_hal_nmea_fuzzer PRIVATE $<TARGET_PROPERTY:rteb_hal,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(rteb_hal_nmea_fuzzer PRIVATE rteb::core)
target_compile_options(rteb_hal_nmea_fuzzer PRIVATE ${rteb_fuzz_flags})
target_link_options(rteb_hal_nmea_fuzzer PRIVATE ${rteb_fuzz_flags})

# Regression run over the seed corpus (no fuzzing): every seed must pass the invariants.
add_test(NAME hal.nmea_fuzzer_seeds
  COMMAND rteb_hal_nmea_fuzzer -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set_tests_properties(hal.nmea_fuzzer_seeds PROPERTIES LABELS fuzz)
