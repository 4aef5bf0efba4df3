# ctl: the reference controller. owt_ctl holds the control laws (bus-independent, RT-safe);
# owt-ctl is the separate program that closes the loop over the bus.
owt_library(ctl SOURCES ctl.c LIBS owt_core)
owt_test(ctl_laws ${OWT_SOURCE_DIR}/tests/ctl/test_ctl.c LIBS owt_ctl owt_core)
