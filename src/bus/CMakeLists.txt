# bus: CAN transports (socketcan, loop), the emulator runtime and the real-time loop.
owt_library(bus SOURCES bus.c bus_loop.c bus_socketcan.c rt.c emu.c emu_map.c emu_log.c
  LIBS owt_can owt_core Threads::Threads)

# Unit tests on the loopback backend and with injected syscall failures (run on the host,
# also under ASan); the private header is reachable from the test sources.
owt_test(bus_loop ${OWT_SOURCE_DIR}/tests/bus/test_bus_loop.c LIBS owt_bus)
owt_test(bus_sys ${OWT_SOURCE_DIR}/tests/bus/test_bus_sys.c LIBS owt_bus)
target_include_directories(test_bus_sys PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Real vcan through tools/vcan-run: the project's SocketCAN code against can-utils.
add_executable(owt_bus_probe ${OWT_SOURCE_DIR}/tests/bus/bus_probe.c)
target_link_libraries(owt_bus_probe PRIVATE owt_bus)
owt_vcan_test(bus_vcan_canutils ${OWT_SOURCE_DIR}/tests/bus/vcan_canutils.sh COUNT 2 TIMEOUT 300)

owt_test(emu ${OWT_SOURCE_DIR}/tests/bus/test_emu.c LIBS owt_bus)
owt_test(emu_sat ${OWT_SOURCE_DIR}/tests/bus/test_emu_sat.c LIBS owt_bus)
owt_test(emu_owt ${OWT_SOURCE_DIR}/tests/bus/test_emu_owt.c LIBS owt_bus)
owt_test(rt ${OWT_SOURCE_DIR}/tests/bus/test_rt.c LIBS owt_bus)
owt_test(emu_alloc ${OWT_SOURCE_DIR}/tests/bus/test_emu_alloc.c LIBS owt_bus)
target_link_options(test_emu_alloc PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free)

# owt-hil run on vcan with can-utils as the peer (needs the owt-hil program)
if(TARGET owt-hil OR EXISTS ${OWT_SOURCE_DIR}/src/app/cmd_run.c)
  owt_vcan_test(bus_vcan_emu ${OWT_SOURCE_DIR}/tests/bus/vcan_emu.sh COUNT 1 TIMEOUT 600)
  # saturation is data: counted, warned once, exit 3, status bit; the issue's case fits (issue 19)
  owt_vcan_test(bus_vcan_saturation ${OWT_SOURCE_DIR}/tests/bus/vcan_saturation.sh COUNT 1 TIMEOUT 900)
  # owt-hil monitor under tmux in the guest: every message at its cycle's rate (issue 19)
  owt_vcan_test(bus_vcan_monitor ${OWT_SOURCE_DIR}/tests/bus/vcan_monitor.sh COUNT 1 TIMEOUT 600)
endif()
# every mapped signal of both matrices holds the extremes of every shipped case (issue 19)
add_test(NAME bus_signal_ranges COMMAND ${OWT_PYTHON} ${OWT_SOURCE_DIR}/tests/bus/signal_ranges.py
         ${CMAKE_BINARY_DIR}/owt-hil ${OWT_SOURCE_DIR})
owt_vcan_test(bus_vcan_lockstep ${OWT_SOURCE_DIR}/tests/bus/vcan_lockstep.sh COUNT 1 TIMEOUT 900)
# lock-step under a 100 000-frame flood with owt-ctl: retries, exact frame accounting,
# the same closed loop as without the flood (issue 13)
owt_vcan_test(bus_vcan_flood ${OWT_SOURCE_DIR}/tests/bus/vcan_flood.sh COUNT 1 TIMEOUT 900)
# hostile command lines and signals: durations under a tick, a signal during start-up,
# a diverging model (issue 13)
owt_vcan_test(bus_vcan_hostile ${OWT_SOURCE_DIR}/tests/bus/vcan_hostile.sh COUNT 1 TIMEOUT 600)

# 60 s of real time at 1 kHz in the guest (reports the histogram): opt-in, not in the
# default suite (-DOWT_RT_LONG=ON; label slow, so the sanitizer pass skips it too).
option(OWT_RT_LONG "Register the 60 s real-time vcan test" OFF)
if(OWT_RT_LONG)
  owt_vcan_test(bus_vcan_rt_long ${OWT_SOURCE_DIR}/tests/bus/vcan_rt_long.sh COUNT 1 TIMEOUT 900)
  set_tests_properties(bus_vcan_rt_long PROPERTIES LABELS "vcan;slow")
endif()
