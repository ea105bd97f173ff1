cmake_minimum_required(VERSION 3.20)
# The version lives here and only here; trike --version and trike.pc read it.
project(trike VERSION 0.1.0 LANGUAGES C
        DESCRIPTION "Linear dynamics of three-wheeled vehicles")

option(TRIKE_BUILD_TESTS "Build the cmocka test suite (ctest)" ON)
option(TRIKE_BUILD_BENCH "Build the benchmarks in tests/bench" ON)
option(TRIKE_WERROR "Treat compiler warnings as errors" OFF)
option(TRIKE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(cmake/TrikeDeps.cmake)

# -Wvla: no variable-length arrays, a size from the input must not decide the stack depth
add_compile_options(-Wall -Wextra -Wvla)
# POSIX.1-2008 for strtok_r, strncasecmp, getopt_long is in glibc with _DEFAULT_SOURCE
add_compile_definitions(_POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
if(TRIKE_WERROR)
  add_compile_options(-Werror)
endif()
if(TRIKE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer harnesses (tests/fuzz, docs/reliability.md): clang only; everything instrumented
# for coverage and built with ASan and UBSan
option(TRIKE_FUZZ "Build the libFuzzer harnesses (clang)" OFF)
if(TRIKE_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TRIKE_FUZZ needs clang (CC=clang): libFuzzer is part of clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  # small buffers and thresholds, so that inputs of a few KB reach what large files reach
  # (the shard reader's refill, the model reader's matrix scanner)
  add_compile_definitions(TRIKE_FUZZ_BUILD)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(lib)
add_subdirectory(tools)

if(TRIKE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(examples)
  add_subdirectory(tests)
endif()

# The Python package (python/, docs/python.md): on by default where Debian's python3-dev and
# python3-numpy are found, for Debian's /usr/bin/python3 (never another Python on the PATH).
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the trike package is built for")
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
option(TRIKE_PYTHON "Build the trike Python package (python3-dev, python3-numpy)" ${Python3_NumPy_FOUND})
if(TRIKE_PYTHON)
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy REQUIRED)
  add_subdirectory(python)
endif()

# ---- install, CMake package, pkg-config ---------------------------------------------------
install(DIRECTORY lib/include/trike DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS trike_shared trike_static trike_cli
        EXPORT trikeTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT trikeTargets NAMESPACE trike::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trike)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/trikeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/trikeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trike)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/trikeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/trikeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/trikeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trike)
# trike.pc finds its prefix from its own place, so an installed tree can be moved
file(RELATIVE_PATH TRIKE_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" TRIKE_PC_TO_PREFIX "${TRIKE_PC_TO_PREFIX}")
configure_file(cmake/trike.pc.in ${CMAKE_CURRENT_BINARY_DIR}/trike.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/trike.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
