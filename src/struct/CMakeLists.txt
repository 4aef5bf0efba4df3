owt_library(struct SOURCES soil.c wave.c LIBS owt_core)
owt_test(soil ${OWT_SOURCE_DIR}/tests/struct/test_soil.c LIBS owt_struct owt_core)
owt_test(wave ${OWT_SOURCE_DIR}/tests/struct/test_wave.c LIBS owt_struct owt_core)
