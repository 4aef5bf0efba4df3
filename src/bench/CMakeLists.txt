# bench: benchmark programs (not tests; tools/bench runs them in a Release build and prints
# the table of BENCHMARKS.md). Each program is built when the parts it measures exist, and
# smoke tests run each for a tiny count so they cannot rot (label bench; the SocketCAN ones
# also carry label vcan and run through tools/vcan-run).
add_library(owt_bench_util STATIC bench_util.c)
target_include_directories(owt_bench_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${OWT_SOURCE_DIR}/include)

add_executable(owt-bench-pingpong pingpong.c)
target_link_libraries(owt-bench-pingpong PRIVATE owt_bench_util)
set(OWT_BENCH_PROGRAMS owt-bench-pingpong)

if(EXISTS ${OWT_SOURCE_DIR}/src/struct/sim.c)
  add_executable(owt-bench-step bench_step.c)
  target_link_libraries(owt-bench-step PRIVATE owt_bench_util owt_struct owt_core)
  list(APPEND OWT_BENCH_PROGRAMS owt-bench-step)
  if(EXISTS ${OWT_SOURCE_DIR}/src/bus/emu.c)
    add_executable(owt-bench-rt bench_rt.c)
    target_link_libraries(owt-bench-rt PRIVATE owt_bench_util owt_bus owt_can owt_struct owt_core)
    list(APPEND OWT_BENCH_PROGRAMS owt-bench-rt)
  endif()
endif()

set_target_properties(${OWT_BENCH_PROGRAMS} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_custom_target(bench_programs DEPENDS ${OWT_BENCH_PROGRAMS})

# Smoke tests: tiny counts, no timing asserted (the programs only have to run and print).
add_test(NAME bench_smoke COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh ${CMAKE_BINARY_DIR} host)
set_tests_properties(bench_smoke PROPERTIES LABELS bench TIMEOUT 300
  ENVIRONMENT "OWT_SOURCE_DIR=${OWT_SOURCE_DIR};OWT_BUILD_DIR=${CMAKE_BINARY_DIR}")
add_test(NAME bench_smoke_vcan
  COMMAND ${OWT_SOURCE_DIR}/tools/vcan-run -n 1 -- bash ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh ${CMAKE_BINARY_DIR} vcan)
set_tests_properties(bench_smoke_vcan PROPERTIES LABELS "bench;vcan" TIMEOUT 300
  ENVIRONMENT "OWT_SOURCE_DIR=${OWT_SOURCE_DIR};OWT_BUILD_DIR=${CMAKE_BINARY_DIR}")
