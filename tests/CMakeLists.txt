# trike tests: one cmocka executable per module, run by ctest. Reference data in tests/data
# (provenance in tests/data/README.md).
add_library(trike_test_support STATIC support.c)
target_link_libraries(trike_test_support PUBLIC trike_static trike_cli_parse PkgConfig::TRIKE_CMOCKA PkgConfig::TRIKE_FYAML)
target_compile_definitions(trike_test_support PUBLIC
  TRIKE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  TRIKE_EXAMPLES="${PROJECT_SOURCE_DIR}/examples"
  TRIKE_CLI_PATH="$<TARGET_FILE:trike_cli>")
target_include_directories(trike_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/lib)

foreach(t test_core test_dtoa test_modal test_bicycle test_octave test_model test_cli test_freq test_margins test_vehicle test_steering test_sensitivity test_sweep test_check test_sim test_ride test_stream test_loop test_design)
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE trike_test_support)
  add_test(NAME ${t} COMMAND ${t})
endforeach()
add_dependencies(test_cli trike_cli)
add_dependencies(test_stream trike_cli)

# Fault injection: every allocation trike makes is failed in turn (the libc allocator is
# wrapped at link time, so the library itself carries no test hook).
add_executable(test_alloc test_alloc.c)
target_link_libraries(test_alloc PRIVATE trike_test_support
  "-Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc")
add_test(NAME test_alloc COMMAND test_alloc)

# Examples are complete programs whose output is checked.
add_test(NAME example_bicycle_modes COMMAND example_bicycle_modes)
set_tests_properties(example_bicycle_modes PROPERTIES
  PASS_REGULAR_EXPRESSION "weave  -0\\.7753418821958[0-9]* \\+- 4\\.464867713788")

add_subdirectory(fuzz)

if(TRIKE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# the shared library's exports are the public headers' functions (trike/export.h)
find_program(TRIKE_NM nm)
if(TRIKE_NM)
  file(GLOB trike_public_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/include/trike/*.h)
  list(APPEND trike_public_headers ${PROJECT_BINARY_DIR}/include/trike/version.h)
  add_test(NAME exports COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:trike_shared> -DNM=${TRIKE_NM}
                                "-DHEADERS=${trike_public_headers}" -P ${CMAKE_CURRENT_SOURCE_DIR}/exports.cmake)
endif()

# every plot kind rendered to PNG and checked as a reader sees it (rsvg-convert, numpy)
add_test(NAME plot_render COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/plot/run_checks.sh $<TARGET_FILE:trike_cli>
         ${PROJECT_SOURCE_DIR}/examples)
set_tests_properties(plot_render PROPERTIES SKIP_RETURN_CODE 77)

# the library's folders include only their own layer and those below (docs/architecture.md)
add_test(NAME layers COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layers.cmake)
