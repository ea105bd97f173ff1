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
