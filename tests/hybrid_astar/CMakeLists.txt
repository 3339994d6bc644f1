rteb_add_test(NAME rteb_hybrid_astar_tests
  SOURCES reeds_shepp_test.cpp motion_primitives_test.cpp collision_checker_test.cpp hybrid_astar_test.cpp bin_index_test.cpp open_list_test.cpp
    search_kernels_test.cpp shot_bound_test.cpp
  DEPS rteb::hybrid_astar)
# The shared scenario worlds live in tests/support/.
target_include_directories(rteb_hybrid_astar_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# bin_index_test.cpp and open_list_test.cpp test the search's private containers.
target_include_directories(rteb_hybrid_astar_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/hybrid_astar)
# The child kernel's test compares it with the per-child formulas operation for operation: no
# FMA contraction in either (the kernel is built without it too).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(search_kernels_test.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
endif()
