# Benchmarks: built with the tests, never run by ctest (timings do not belong in unit tests).
# Run them with tests/bench/run (docs/performance.md).
add_executable(bench_modal bench_modal.c)
target_link_libraries(bench_modal PRIVATE trike_static)
# bench_freq's reference needs __float128 (GCC's libquadmath); other compilers skip it
include(CheckIncludeFile)
check_include_file(quadmath.h TRIKE_HAVE_QUADMATH)
if(TRIKE_HAVE_QUADMATH)
  add_executable(bench_freq bench_freq.c)
  target_link_libraries(bench_freq PRIVATE trike_static quadmath)
endif()
add_executable(bench_sweep bench_sweep.c)
target_link_libraries(bench_sweep PRIVATE trike_static)
add_executable(bench_sim bench_sim.c)
target_link_libraries(bench_sim PRIVATE trike_static)
# Yardsticks of tests/bench/output (issue 13): %.17g CSV printing and an empty process. Same
# compiler and flags as the rest, but not linked with trike_static: its public dependencies
# (OpenBLAS, LAPACKE, libfyaml) would be loaded at start-up and an "empty" process would no
# longer be empty.
add_executable(bench_print17 bench_print17.c)
target_link_libraries(bench_print17 PRIVATE m)
add_executable(empty empty.c)
# trike_dtoa's round trip of 10^8 random bit patterns and its speed (bench_dtoa [N] [SAMPLE] [REPEATS])
add_executable(bench_dtoa bench_dtoa.c)
target_link_libraries(bench_dtoa PRIVATE trike_static)
# the model reader on large matrices in every layout against a strtod loop (bench_reader DIR [N] [REPEATS])
add_executable(bench_reader bench_reader.c)
target_link_libraries(bench_reader PRIVATE trike_static)
# a --vary map's cost against one sweep over as many speeds (bench_map [REPEATS])
add_executable(bench_map bench_map.c)
target_link_libraries(bench_map PRIVATE trike_static)
