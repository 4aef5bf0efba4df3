# can: frames, DBC reader, signal codec, logs, E2E protection (src/can).
owt_test(frame test_frame.c LIBS owt_can)
owt_test(dbc test_dbc.c LIBS owt_can)
owt_test(dbc_hostile test_dbc_hostile.c LIBS owt_can)
owt_test(e2e test_e2e.c LIBS owt_can)
owt_test(canlog test_canlog.c LIBS owt_can)
owt_test(canlog_hostile test_canlog_hostile.c LIBS owt_can)
owt_test(matrix test_matrix.c LIBS owt_can)
owt_test(wire test_wire.c LIBS owt_can)
# the one binder of the mapping document (owt/busmap.h) on the bus tests' matrix
owt_test(busmap test_busmap.c LIBS owt_can)
# the `owt-hil dbc` command, compiled into its test so it runs without the whole program
owt_test(cmd_dbc test_cmd_dbc.c LIBS owt_can)
target_sources(test_cmd_dbc PRIVATE ${OWT_SOURCE_DIR}/src/app/cmd_dbc.c ${OWT_SOURCE_DIR}/src/app/app_dbc_decode.c)
target_link_libraries(test_cmd_dbc PRIVATE owt_core)
