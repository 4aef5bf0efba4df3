# can: frames, DBC reader, signal codec, logs (candump, ASC), E2E protection.
owt_library(can SOURCES frame.c dbc.c sigcodec.c e2e.c canlog.c LIBS owt_core)
owt_test(frame ${OWT_SOURCE_DIR}/tests/can/test_frame.c LIBS owt_can)
owt_test(dbc ${OWT_SOURCE_DIR}/tests/can/test_dbc.c LIBS owt_can)
owt_test(e2e ${OWT_SOURCE_DIR}/tests/can/test_e2e.c LIBS owt_can)
owt_test(canlog ${OWT_SOURCE_DIR}/tests/can/test_canlog.c LIBS owt_can)
owt_test(matrix ${OWT_SOURCE_DIR}/tests/can/test_matrix.c LIBS owt_can)
# the `owt-hil dbc` command, compiled into its test so it runs without the whole program
owt_test(cmd_dbc ${OWT_SOURCE_DIR}/tests/can/test_cmd_dbc.c LIBS owt_can)
target_sources(test_cmd_dbc PRIVATE ${OWT_SOURCE_DIR}/src/app/cmd_dbc.c)
