# can: frames, DBC reader, signal codec, logs (candump, ASC), E2E protection.
owt_library(can SOURCES frame.c dbc.c sigcodec.c e2e.c canlog.c LIBS owt_core)
owt_test(frame ${OWT_SOURCE_DIR}/tests/can/test_frame.c LIBS owt_can)
owt_test(dbc ${OWT_SOURCE_DIR}/tests/can/test_dbc.c LIBS owt_can)
owt_test(e2e ${OWT_SOURCE_DIR}/tests/can/test_e2e.c LIBS owt_can)
owt_test(canlog ${OWT_SOURCE_DIR}/tests/can/test_canlog.c LIBS owt_can)
owt_test(matrix ${OWT_SOURCE_DIR}/tests/can/test_matrix.c LIBS owt_can)
