# Fuzz harnesses (docs/reliability.md). Every harness is built with replay.c and run by ctest
# on its corpus (seeds and the crashes and hangs found, kept as regressions), with any
# compiler; with TRIKE_FUZZ=ON (clang) each is also a libFuzzer binary fuzz_NAME, which
# .ci/run runs for a bounded time under ASan and UBSan.
set(TRIKE_FUZZ_HARNESSES model set ranges road signal baseline shard study)
add_library(trike_fuzz_support STATIC fuzz.c)
target_link_libraries(trike_fuzz_support PUBLIC trike_static trike_cli_parse)
foreach(h ${TRIKE_FUZZ_HARNESSES})
  add_executable(fuzz_${h}_replay fuzz_${h}.c replay.c)
  target_link_libraries(fuzz_${h}_replay PRIVATE trike_fuzz_support)
  add_test(NAME fuzz_replay_${h} COMMAND fuzz_${h}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${h})
  if(TRIKE_FUZZ)
    add_executable(fuzz_${h} fuzz_${h}.c)
    target_link_libraries(fuzz_${h} PRIVATE trike_fuzz_support)
    target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
