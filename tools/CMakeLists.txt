# The trike CLI: a thin client of the public API, one file per subcommand.
set(TRIKE_CLI_SOURCES main.c cli.c cli_freq.c cli_loop.c cmd_info.c cmd_modes.c cmd_tf.c cmd_bode.c cmd_margins.c cmd_limits.c
    cmd_sweep.c cmd_merge.c cmd_check.c cmd_sim.c cmd_ride.c cmd_export.c cli_design.c cmd_boundary.c
    cmd_tune.c)

# The CLI's parsers of command-line values (speeds with units, ranges), a library of their
# own so that the tests and the fuzzers reach them.
add_library(trike_cli_parse STATIC cli_parse.c)
target_include_directories(trike_cli_parse PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/lib/include ${PROJECT_BINARY_DIR}/include)
target_link_libraries(trike_cli_parse PUBLIC m)

# Start-up (docs/performance.md): mapping and relocating the shared OpenBLAS, its LAPACK,
# LAPACKE and libgfortran costs every command about 6 ms, more than the work of most. Where
# Debian's archives of them are installed (libopenblas-pthread-dev, liblapacke-dev and
# libgfortran-12-dev ship them) the CLI links those, and libtrike's objects directly; the
# library itself (libtrike.so, libtrike.a) links the shared ones as before.
option(TRIKE_CLI_STATIC_BLAS "link the trike CLI with the OpenBLAS, LAPACKE, libgfortran and FFTW archives" ON)
set(trike_cli_static OFF)
if(TRIKE_CLI_STATIC_BLAS)
  find_file(TRIKE_OPENBLAS_A libopenblas.a PATHS ${TRIKE_OPENBLAS_LIBRARY_DIRS} NO_DEFAULT_PATH)
  find_library(TRIKE_LAPACKE_A NAMES liblapacke.a)
  find_library(TRIKE_FFTW_A NAMES libfftw3.a)
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libgfortran.a
                  OUTPUT_VARIABLE TRIKE_GFORTRAN_A OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libquadmath.a
                  OUTPUT_VARIABLE TRIKE_QUADMATH_A OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(TRIKE_OPENBLAS_A AND TRIKE_LAPACKE_A AND TRIKE_FFTW_A AND IS_ABSOLUTE "${TRIKE_GFORTRAN_A}" AND IS_ABSOLUTE "${TRIKE_QUADMATH_A}")
    set(trike_cli_static ON)
  else()
    message(STATUS "trike CLI: no static OpenBLAS/LAPACKE/libgfortran; linking the shared libtrike")
  endif()
endif()

if(trike_cli_static)
  add_executable(trike_cli ${TRIKE_CLI_SOURCES} $<TARGET_OBJECTS:trike_obj>)
  target_include_directories(trike_cli PRIVATE ${PROJECT_SOURCE_DIR}/lib/include ${PROJECT_BINARY_DIR}/include)
  target_link_libraries(trike_cli PRIVATE trike_cli_parse ${TRIKE_LAPACKE_A} ${TRIKE_OPENBLAS_A} ${TRIKE_GFORTRAN_A}
                        ${TRIKE_QUADMATH_A} ${TRIKE_FFTW_A} PkgConfig::TRIKE_FYAML ${CMAKE_DL_LIBS} Threads::Threads m)
  target_compile_definitions(trike_cli PRIVATE TRIKE_CLI_STATIC_BLAS)
  # not position-independent: OpenBLAS's tables of kernels would otherwise take 12,000
  # relative relocations, each a write to a page of the binary, at every start
  include(CheckPIESupported)
  check_pie_supported()
  set_target_properties(trike_cli PROPERTIES POSITION_INDEPENDENT_CODE OFF)
else()
  add_executable(trike_cli ${TRIKE_CLI_SOURCES})
  target_link_libraries(trike_cli PRIVATE trike_cli_parse trike::trike ${CMAKE_DL_LIBS})
  # run from the build tree without installing
  set_target_properties(trike_cli PROPERTIES BUILD_RPATH "$<TARGET_FILE_DIR:trike_shared>"
                        INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()
set_target_properties(trike_cli PROPERTIES OUTPUT_NAME trike)
