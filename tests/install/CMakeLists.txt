# A consumer of an installed trike: find_package(trike) and the trike::trike target.
# Built by .ci/run against `cmake --install` into a scratch prefix.
cmake_minimum_required(VERSION 3.20)
project(trike_consumer LANGUAGES C)
find_package(trike 0.1 REQUIRED)
add_executable(consumer ${CMAKE_CURRENT_SOURCE_DIR}/../../examples/bicycle_modes.c)
target_compile_definitions(consumer PRIVATE TRIKE_EXAMPLE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../examples")
target_link_libraries(consumer PRIVATE trike::trike)
