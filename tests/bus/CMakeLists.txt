# bus: the transports (src/bus) and the emulator runtime on top of them (src/runtime).

# Unit tests on the loopback backend and with injected syscall failures (run on the host,
# also under ASan); the private header is reachable from the test sources.
owt_test(bus_loop test_bus_loop.c LIBS owt_bus)
owt_test(bus_sys test_bus_sys.c LIBS owt_bus)
target_include_directories(test_bus_sys PRIVATE ${OWT_SOURCE_DIR}/src/bus)
# batched reads and sends (recvmmsg/sendmmsg) counted on a fake kernel, the emulator's
# lock-step turn among them (issue 18)
owt_test(bus_batch test_bus_batch.c LIBS owt_runtime)
target_include_directories(test_bus_batch PRIVATE ${OWT_SOURCE_DIR}/src/bus)

# Real vcan through tools/vcan-run: the project's SocketCAN code against can-utils.
add_executable(owt_bus_probe bus_probe.c)
target_link_libraries(owt_bus_probe PRIVATE owt_bus)
owt_vcan_test(bus_vcan_canutils ${CMAKE_CURRENT_SOURCE_DIR}/vcan_canutils.sh COUNT 2 TIMEOUT 300)

# The emulator runtime (src/runtime) on the loopback backend with the toy plant.
owt_test(emu test_emu.c LIBS owt_runtime)
owt_test(emu_sat test_emu_sat.c LIBS owt_runtime)
owt_test(emu_owt test_emu_owt.c LIBS owt_runtime)
owt_test(emu_contract test_emu_contract.c LIBS owt_runtime)
# the default run's turbine is live: damper and pitch commands act (issue 20)
owt_test(emu_live test_emu_live.c LIBS owt_runtime owt_struct TIMEOUT 300)
owt_test(rt test_rt.c LIBS owt_runtime)
owt_test(emu_alloc test_emu_alloc.c LIBS owt_runtime)
target_link_options(test_emu_alloc PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free)

# owt-hil run on vcan with can-utils as the peer
owt_vcan_test(bus_vcan_emu ${CMAKE_CURRENT_SOURCE_DIR}/vcan_emu.sh COUNT 1 TIMEOUT 600)
# saturation is data: counted, warned once, exit 3, status bit; the issue's case fits (issue 19)
owt_vcan_test(bus_vcan_saturation ${CMAKE_CURRENT_SOURCE_DIR}/vcan_saturation.sh COUNT 1 TIMEOUT 900)
# replay of a bursty log: every frame, lateness reported (issue 19)
owt_vcan_test(bus_vcan_replay_burst ${CMAKE_CURRENT_SOURCE_DIR}/vcan_replay_burst.sh COUNT 1 TIMEOUT 300)
# owt-hil monitor under tmux in the guest: every message at its cycle's rate (issue 19)
owt_vcan_test(bus_vcan_monitor ${CMAKE_CURRENT_SOURCE_DIR}/vcan_monitor.sh COUNT 1 TIMEOUT 600)
# every mapped signal of both matrices holds the extremes of every shipped case (issue 19)
add_test(NAME bus_signal_ranges COMMAND ${OWT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/signal_ranges.py
         $<TARGET_FILE:owt-hil> ${OWT_SOURCE_DIR})
owt_vcan_test(bus_vcan_lockstep ${CMAKE_CURRENT_SOURCE_DIR}/vcan_lockstep.sh COUNT 1 TIMEOUT 900)
# lock-step under a 100 000-frame flood with owt-ctl: retries, exact frame accounting,
# the same closed loop as without the flood (issue 13)
owt_vcan_test(bus_vcan_flood ${CMAKE_CURRENT_SOURCE_DIR}/vcan_flood.sh COUNT 1 TIMEOUT 900)
# hostile command lines and signals: durations under a tick, a signal during start-up,
# a diverging model (issue 13)
owt_vcan_test(bus_vcan_hostile ${CMAKE_CURRENT_SOURCE_DIR}/vcan_hostile.sh COUNT 1 TIMEOUT 600)
# the bus contract (issue 20): resim of faulted and FD runs from the log header, FD frames
# on a classic run counted
owt_vcan_test(bus_vcan_contract ${CMAKE_CURRENT_SOURCE_DIR}/vcan_contract.sh COUNT 1 TIMEOUT 600)
# an independent python-can controller written from docs/icd.md and the DBC only
owt_vcan_test(bus_vcan_icd ${CMAKE_CURRENT_SOURCE_DIR}/vcan_icd.sh COUNT 1 TIMEOUT 600)
# docs/icd.md is what tools/gen-icd writes from the DBCs, mappings and configuration
# (issue 20): stale -> fails (skips without PyYAML)
add_test(NAME docs_icd COMMAND ${OWT_PYTHON} ${OWT_SOURCE_DIR}/tools/gen-icd $<TARGET_FILE:owt-hil> --check)
set_tests_properties(docs_icd PROPERTIES SKIP_RETURN_CODE 77)

# 60 s of real time at 1 kHz in the guest (reports the histogram): opt-in, not in the
# default suite (-DOWT_RT_LONG=ON; label slow, so the sanitizer pass skips it too).
option(OWT_RT_LONG "Register the 60 s real-time vcan test" OFF)
if(OWT_RT_LONG)
  owt_vcan_test(bus_vcan_rt_long ${CMAKE_CURRENT_SOURCE_DIR}/vcan_rt_long.sh COUNT 1 TIMEOUT 900)
  set_tests_properties(bus_vcan_rt_long PROPERTIES LABELS "vcan;slow")
endif()
