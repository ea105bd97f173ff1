# Example programs: complete, small, and run by ctest (tests/CMakeLists.txt checks output).
add_executable(example_bicycle_modes bicycle_modes.c)
target_link_libraries(example_bicycle_modes PRIVATE trike::trike)
target_compile_definitions(example_bicycle_modes PRIVATE TRIKE_EXAMPLE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
set_target_properties(example_bicycle_modes PROPERTIES BUILD_RPATH "$<TARGET_FILE_DIR:trike_shared>")
