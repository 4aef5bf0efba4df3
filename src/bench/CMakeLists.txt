# bench: benchmark programs (not tests; tools/bench runs them in a Release build and prints
# the table of BENCHMARKS.md). Their smoke tests are in tests/bench/.
add_library(owt_bench_util STATIC bench_util.c)
target_include_directories(owt_bench_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${OWT_SOURCE_DIR}/include)

add_executable(owt-bench-pingpong pingpong.c)
target_link_libraries(owt-bench-pingpong PRIVATE owt_bench_util)
add_executable(owt-bench-step bench_step.c bench_timed.c)
target_link_libraries(owt-bench-step PRIVATE owt_bench_util owt_struct owt_core)
add_executable(owt-bench-rt bench_rt.c)
target_link_libraries(owt-bench-rt PRIVATE owt_bench_util owt_runtime owt_bus owt_can owt_struct owt_core)
set(OWT_BENCH_PROGRAMS owt-bench-pingpong owt-bench-step owt-bench-rt)

set_target_properties(${OWT_BENCH_PROGRAMS} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_custom_target(bench_programs DEPENDS ${OWT_BENCH_PROGRAMS})
