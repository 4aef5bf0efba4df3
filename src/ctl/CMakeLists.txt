# ctl: the reference controller. owt_ctl holds the control laws (bus-independent, RT-safe);
# owt-ctl is the separate program that closes the loop over the bus.
owt_library(ctl SOURCES ctl.c LIBS owt_core)
owt_test(ctl_laws ${OWT_SOURCE_DIR}/tests/ctl/test_ctl.c LIBS owt_ctl owt_core)
# The experiment file, metrics and report of `owt-hil experiment` (src/app/app_experiment.c).
owt_test(ops_experiment ${OWT_SOURCE_DIR}/tests/ops/test_experiment.c LIBS owt_ctl owt_analysis owt_core)
target_sources(test_ops_experiment PRIVATE ${OWT_SOURCE_DIR}/src/app/app_experiment.c)
# owt-hil's experiment/resim commands use the control laws; src/app is configured before
# this folder, so the link is added from here.
if(TARGET owt-hil)
  target_link_libraries(owt-hil PRIVATE owt_ctl)
endif()
