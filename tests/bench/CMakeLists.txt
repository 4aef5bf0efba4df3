# Smoke tests of the benchmark programs (src/bench): tiny counts, no timing asserted (the
# programs only have to run and print), so they cannot rot (label bench; the SocketCAN ones
# also carry label vcan and run through tools/vcan-run).
add_test(NAME bench_smoke COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh ${CMAKE_BINARY_DIR} host)
set_tests_properties(bench_smoke PROPERTIES LABELS bench TIMEOUT 300
  ENVIRONMENT "OWT_SOURCE_DIR=${OWT_SOURCE_DIR};OWT_BUILD_DIR=${CMAKE_BINARY_DIR}")
add_test(NAME bench_smoke_vcan
  COMMAND ${OWT_SOURCE_DIR}/tools/vcan-run -n 1 -- bash ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh ${CMAKE_BINARY_DIR} vcan)
set_tests_properties(bench_smoke_vcan PROPERTIES LABELS "bench;vcan" TIMEOUT 300
  ENVIRONMENT "OWT_SOURCE_DIR=${OWT_SOURCE_DIR};OWT_BUILD_DIR=${CMAKE_BINARY_DIR}")
