# libtrike: one object library compiled once, packaged as shared and static.
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.h.in
               ${PROJECT_BINARY_DIR}/include/trike/version.h @ONLY)

# The default model is compiled in from its YAML file (examples/), so the binary and the
# example can never disagree.
set(TRIKE_DEFAULT_MODEL ${PROJECT_SOURCE_DIR}/examples/auto-rickshaw.yaml)
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/default_model.c
  COMMAND ${CMAKE_COMMAND} -DIN=${TRIKE_DEFAULT_MODEL} -DOUT=${PROJECT_BINARY_DIR}/default_model.c
          -P ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${TRIKE_DEFAULT_MODEL} ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
  COMMENT "Embedding the default model")

set(TRIKE_SOURCES
  linalg/mat.c
  linalg/bigmem.c
  linalg/status.c
  linalg/solve.c
  linalg/assign.c
  linalg/balance.c
  lti/ss.c
  lti/sos.c
  lti/modal.c
  lti/sensitivity.c
  lti/freq.c
  lti/freq_modal.c
  lti/tf.c
  lti/zeros.c
  lti/minreal.c
  lti/margin.c
  lti/loop.c
  lti/tmpfile.c
  lti/sim.c
  lti/stepinfo.c
  linalg/expm.c
  linalg/eig.c
  io/yaml.c
  io/yaml_lift.c
  model/model.c
  model/eval.c
  model/labels.c
  model/track.c
  model/modes_at.c
  model/sweep.c
  model/sweep_cont.c
  model/sweep_track.c
  model/sweep_crit.c
  model/sweep_shard.c
  model/sweep_store.c
  model/param.c
  io/model.c
  io/table.c
  io/format.c
  io/dtoa.c
  io/json.c
  io/writers.c
  io/tf_write.c
  io/bode_write.c
  io/margins_write.c
  io/limits_write.c
  io/ride_write.c
  io/sim_write.c
  io/version.c
  io/plot.c
  io/file.c
  io/plplot_load.c
  io/sweep_json.c
  io/baseline.c
  io/vehicle_yaml.c
  io/csv.c
  io/road_spec.c
  io/export.c
  io/vary_write.c
  io/vary_read.c
  io/design_write.c
  io/suggest.c
  vehicle/build.c
  vehicle/quarter_car.c
  vehicle/three_wheeler.c
  vehicle/limits.c
  vehicle/labels.c
  vehicle/road.c
  vehicle/camber_loop.c
  vehicle/units.c
  vehicle/ride.c
  vehicle/params.c
  study/param_deriv.c
  study/vary.c
  study/point.c
  study/margin.c
  study/tune.c
  study/trace.c
  study/boundary.c
  study/boundary2.c
  check/match.c
  check/run.c
  check/init.c
  check/report.c
  ${PROJECT_BINARY_DIR}/default_model.c)

add_library(trike_obj OBJECT ${TRIKE_SOURCES})
set_target_properties(trike_obj PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(trike_obj
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# only what lib/include/trike/ declares is exported (trike/export.h)
set_target_properties(trike_obj PROPERTIES C_VISIBILITY_PRESET hidden)
target_link_libraries(trike_obj PUBLIC PkgConfig::TRIKE_LAPACKE PkgConfig::TRIKE_OPENBLAS
                                       PkgConfig::TRIKE_FYAML PkgConfig::TRIKE_FFTW Threads::Threads m)
# PLplot's headers only: the library is opened with dlopen by the first plot
# (io/plplot_load.c), so that the commands that draw nothing do not load it
target_include_directories(trike_obj PRIVATE ${TRIKE_PLPLOT_INCLUDE_DIRS})
target_compile_options(trike_obj PRIVATE ${TRIKE_PLPLOT_CFLAGS_OTHER})

foreach(kind shared static)
  string(TOUPPER ${kind} KIND)
  add_library(trike_${kind} ${KIND} $<TARGET_OBJECTS:trike_obj>)
  set_target_properties(trike_${kind} PROPERTIES OUTPUT_NAME trike)
  target_include_directories(trike_${kind} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endforeach()
target_link_libraries(trike_shared PRIVATE PkgConfig::TRIKE_LAPACKE PkgConfig::TRIKE_OPENBLAS
                                           PkgConfig::TRIKE_FYAML PkgConfig::TRIKE_FFTW ${CMAKE_DL_LIBS}
                                           Threads::Threads PUBLIC m)
target_link_libraries(trike_static PUBLIC PkgConfig::TRIKE_LAPACKE PkgConfig::TRIKE_OPENBLAS
                                          PkgConfig::TRIKE_FYAML PkgConfig::TRIKE_FFTW ${CMAKE_DL_LIBS}
                                          Threads::Threads m)
set_target_properties(trike_shared PROPERTIES VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR} EXPORT_NAME trike)
set_target_properties(trike_static PROPERTIES EXPORT_NAME trike_static)
add_library(trike::trike ALIAS trike_shared)
add_library(trike::trike_static ALIAS trike_static)

install(FILES ${PROJECT_BINARY_DIR}/include/trike/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/trike)

# Complex products and quotients in the O(n^2)-per-frequency loops: without this gcc calls
# __muldc3/__divdc3 (Annex G inf/nan recovery) for every complex multiply. The operands there
# are finite by construction (checked at set-up), and the quotients' |b|^2 cannot overflow
# for matrices of physical size, so the textbook formulas are exact enough and 2-3x faster.
# (gcc's flag; clang before 18 has none, and computes them the careful way.)
include(CheckCCompilerFlag)
check_c_compiler_flag(-fcx-limited-range TRIKE_HAVE_CX_LIMITED_RANGE)
if(TRIKE_HAVE_CX_LIMITED_RANGE)
  set(TRIKE_CX_FLAG -fcx-limited-range)
endif()
set_source_files_properties(lti/freq.c PROPERTIES COMPILE_OPTIONS "${TRIKE_CX_FLAG}")
# the sweep: the same for its O(n^2) complex loops, and -O3 to vectorise its small products
set_source_files_properties(model/sweep.c model/sweep_cont.c model/sweep_track.c model/sweep_crit.c
                            model/sweep_shard.c
                            PROPERTIES COMPILE_OPTIONS "${TRIKE_CX_FLAG};-O3")
# The error-free transformations of the modal set-up need every rounding where it is written
# (no fused multiply-add the source does not ask for); -O3 vectorises the per-frequency sums
# (their four lanes of partial sums are written out, so no reassociation is needed).
set_source_files_properties(lti/freq_modal.c PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-O3")
