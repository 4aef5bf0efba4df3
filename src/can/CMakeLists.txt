# can: frames, DBC reader, signal codec, logs (candump, ASC), E2E protection.
owt_library(can SOURCES frame.c dbc.c dbc_lex.c dbc_db.c sigcodec.c e2e.c canlog.c candump_console.c LIBS owt_core)
owt_test(frame ${OWT_SOURCE_DIR}/tests/can/test_frame.c LIBS owt_can)
owt_test(dbc ${OWT_SOURCE_DIR}/tests/can/test_dbc.c LIBS owt_can)
owt_test(dbc_hostile ${OWT_SOURCE_DIR}/tests/can/test_dbc_hostile.c LIBS owt_can)
owt_test(e2e ${OWT_SOURCE_DIR}/tests/can/test_e2e.c LIBS owt_can)
owt_test(canlog ${OWT_SOURCE_DIR}/tests/can/test_canlog.c LIBS owt_can)
owt_test(canlog_hostile ${OWT_SOURCE_DIR}/tests/can/test_canlog_hostile.c LIBS owt_can)
owt_test(matrix ${OWT_SOURCE_DIR}/tests/can/test_matrix.c LIBS owt_can)
# the `owt-hil dbc` command, compiled into its test so it runs without the whole program
owt_test(wire ${OWT_SOURCE_DIR}/tests/can/test_wire.c LIBS owt_can)
owt_test(cmd_dbc ${OWT_SOURCE_DIR}/tests/can/test_cmd_dbc.c LIBS owt_can)
target_sources(test_cmd_dbc PRIVATE ${OWT_SOURCE_DIR}/src/app/cmd_dbc.c ${OWT_SOURCE_DIR}/src/app/app_dbc_decode.c)
target_link_libraries(test_cmd_dbc PRIVATE owt_core)

# The fuzz corpus kept in the repository (tests/fuzz/corpus/<target>/: crash inputs found
# once, hand-written hostile inputs) replayed through each fuzz target's entry point with an
# ordinary main() (tests/fuzz/replay.c), in every build: a crash input that comes back fails.
foreach(t frame candump asc dbc cfg)
  file(GLOB corpus_files ${OWT_SOURCE_DIR}/tests/fuzz/corpus/${t}/*)
  if(corpus_files)
    add_executable(replay_${t} ${OWT_SOURCE_DIR}/tests/fuzz/fuzz_${t}.c ${OWT_SOURCE_DIR}/tests/fuzz/replay.c)
    target_link_libraries(replay_${t} PRIVATE owt_can owt_core)
    add_test(NAME fuzz_corpus_${t} COMMAND replay_${t} ${OWT_SOURCE_DIR}/tests/fuzz/corpus/${t})
  endif()
endforeach()

# libFuzzer targets (tests/fuzz/), only with -DOWT_FUZZ=ON and CC=clang; tools/fuzz-run
# builds them in build-fuzz and runs each with a seed corpus from the shared DBCs and logs.
# In ctest each gets a short bounded run (label "fuzz").
if(OWT_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "OWT_FUZZ=ON needs clang: configure with CC=clang")
  endif()
  # Coverage feedback from the libraries needs them built with -fsanitize=fuzzer-no-link;
  # tools/fuzz-run passes that (and ASan/UBSan) for the whole build through CMAKE_C_FLAGS,
  # so the ordinary test programs of the fuzz build link too.
  if(NOT CMAKE_C_FLAGS MATCHES "fuzzer-no-link")
    message(STATUS "OWT_FUZZ: libraries built without -fsanitize=fuzzer-no-link (use tools/fuzz-run)")
  endif()
  foreach(t frame candump asc dbc cfg)
    add_executable(fuzz_${t} ${OWT_SOURCE_DIR}/tests/fuzz/fuzz_${t}.c)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${t} PRIVATE owt_can owt_core)
    set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
    add_test(NAME fuzz_${t} COMMAND ${OWT_SOURCE_DIR}/tools/fuzz-run --no-build -t 5 -B ${CMAKE_BINARY_DIR} ${t})
    set_tests_properties(fuzz_${t} PROPERTIES LABELS fuzz TIMEOUT 120
      ENVIRONMENT "OWT_DATA_DIR=${OWT_DATA_DIR};OWT_SOURCE_DIR=${OWT_SOURCE_DIR}")
  endforeach()
endif()
