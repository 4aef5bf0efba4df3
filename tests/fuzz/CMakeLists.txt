# fuzz: the libFuzzer targets of the CAN and configuration parsers (src/can, src/core).

# The fuzz corpus kept in the repository (tests/fuzz/corpus/<target>/: crash inputs found
# once, hand-written hostile inputs) replayed through each fuzz target's entry point with an
# ordinary main() (tests/fuzz/replay.c), in every build: a crash input that comes back fails.
foreach(t frame candump asc dbc cfg expr)
  file(GLOB corpus_files ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}/*)
  if(corpus_files)
    add_executable(replay_${t} fuzz_${t}.c replay.c)
    target_link_libraries(replay_${t} PRIVATE owt_can owt_analysis owt_core)
    add_test(NAME fuzz_corpus_${t} COMMAND replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  endif()
endforeach()

# libFuzzer targets, only with -DOWT_FUZZ=ON and CC=clang; tools/fuzz-run builds them in
# build-fuzz and runs each with a seed corpus from the shared DBCs and logs. In ctest each
# gets a short bounded run (label "fuzz").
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
  foreach(t frame candump asc dbc cfg expr)
    add_executable(fuzz_${t} fuzz_${t}.c)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${t} PRIVATE owt_can owt_analysis owt_core)
    set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
    add_test(NAME fuzz_${t} COMMAND ${OWT_SOURCE_DIR}/tools/fuzz-run --no-build -t 5 -B ${CMAKE_BINARY_DIR} ${t})
    set_tests_properties(fuzz_${t} PROPERTIES LABELS fuzz TIMEOUT 120
      ENVIRONMENT "OWT_DATA_DIR=${OWT_DATA_DIR};OWT_SOURCE_DIR=${OWT_SOURCE_DIR}")
  endforeach()
endif()
