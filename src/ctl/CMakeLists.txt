# ctl: the reference controller. owt_ctl holds the control laws (bus-independent, RT-safe)
# and the controller's side of the CAN matrix; owt-ctl is the separate program that closes
# the loop over the bus.
owt_library(ctl SOURCES ctl.c ctl_link.c ctl_loop.c LIBS owt_can owt_bus owt_core)
add_executable(owt-ctl owt_ctl_main.c)
target_link_libraries(owt-ctl PRIVATE owt_ctl owt_can owt_bus owt_core ${MATH_LIB})
set_target_properties(owt-ctl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

owt_test(ctl_laws ${OWT_SOURCE_DIR}/tests/ctl/test_ctl.c LIBS owt_ctl owt_core)
# The experiment file, metrics and report of `owt-hil experiment` (src/app/app_experiment.c).
owt_test(ops_experiment ${OWT_SOURCE_DIR}/tests/ops/test_experiment.c LIBS owt_ctl owt_analysis owt_core)
target_sources(test_ops_experiment PRIVATE ${OWT_SOURCE_DIR}/src/app/app_experiment.c)

# owt-hil's experiment/resim commands use the control laws; src/app is configured before
# this folder, so the link is added from here.
if(TARGET owt-hil)
  target_link_libraries(owt-hil PRIVATE owt_ctl owt_discon)
endif()
# The bus side against the real emulator runtime on the loopback backend (the bus area's toy
# plant, test DBC and mapping from tests/bus).
if(TARGET owt_bus)
  owt_test(ctl_link ${OWT_SOURCE_DIR}/tests/ctl/test_link.c LIBS owt_ctl owt_bus owt_can owt_core)
  # lock-step over a lossy loopback bus: retries, duplicates, bit-identical outputs
  owt_test(ctl_link_loss ${OWT_SOURCE_DIR}/tests/ctl/test_link_loss.c LIBS owt_ctl owt_bus owt_can owt_core)
endif()
# vcan: closed loop over the bus, resim (match and divergence), canplayer + python-can on our
# logs, owt-hil replay of the shared logs (tests/ops/closed_loop.sh), one guest boot.
owt_vcan_test(ops_closed_loop ${OWT_SOURCE_DIR}/tests/ops/closed_loop.sh COUNT 2 TIMEOUT 900)
# vcan: the damper matrix (--quick: off/passive/active, parked rotor in 30 m/s turbulence,
# the reduction asserted from metrics.csv) and the lock-step free decay, one guest boot.
owt_vcan_test(ops_experiment_damper ${OWT_SOURCE_DIR}/tests/ops/experiment.sh COUNT 1 TIMEOUT 1500)
# owt-hil replay of a log whose third line is malformed: exit 2, and (under ASan) no leak of
# the frames read before it (issue 13, item 12)
if(TARGET owt-hil)
  add_test(NAME ops_replay_bad_log
    COMMAND bash -c "\"$0\" replay \"$1\" --bus vcan0 --backend loop; test $? -eq 2"
            $<TARGET_FILE:owt-hil> ${OWT_SOURCE_DIR}/tests/ops/replay_bad.log)
endif()

# The Bladed-interface (DISCON) host: the avrSWAP binding shared by `owt-hil sim --discon`
# and owt-discon (owt/discon.h), and the test controller library it is tested with.
add_library(owt_discon STATIC discon.c discon_link.c)
target_include_directories(owt_discon PUBLIC ${OWT_SOURCE_DIR}/include)
target_link_libraries(owt_discon PUBLIC owt_can owt_core ${CMAKE_DL_LIBS} ${MATH_LIB})
add_library(discon_test SHARED ${OWT_SOURCE_DIR}/tests/ctl/discon_test_lib.c)
target_link_libraries(discon_test PRIVATE ${MATH_LIB})
set_target_properties(discon_test PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      C_VISIBILITY_PRESET hidden)
owt_test(discon ${OWT_SOURCE_DIR}/tests/ctl/test_discon.c LIBS owt_discon owt_core)
target_compile_definitions(test_discon PRIVATE DISCON_TEST_LIB="$<TARGET_FILE:discon_test>")
add_dependencies(test_discon discon_test)
# owt-hil sim --discon with the test library: settling at 15 m/s, the controller period,
# warning and failure modes (safe state, exit 1)
if(TARGET owt-hil)
  add_test(NAME discon_sim COMMAND bash ${OWT_SOURCE_DIR}/tests/ctl/discon_sim.sh
           $<TARGET_FILE:owt-hil> $<TARGET_FILE:discon_test>)
  set_tests_properties(discon_sim PROPERTIES TIMEOUT 600
    ENVIRONMENT "OWT_DATA_ROOT=${OWT_SOURCE_DIR}")
endif()
# owt-discon: a DISCON library as a virtual controller ECU on CAN (docs/controllers.md)
add_executable(owt-discon owt_discon_main.c)
target_link_libraries(owt-discon PRIVATE owt_discon owt_can owt_bus owt_core ${MATH_LIB})
set_target_properties(owt-discon PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# vcan: owt-discon in lock-step, bit-identical with sim --discon (classic and FD), resim,
# the failure mode's safe state (tests/ctl/vcan_discon.sh), one guest boot
owt_vcan_test(ctl_vcan_discon ${OWT_SOURCE_DIR}/tests/ctl/vcan_discon.sh COUNT 1 TIMEOUT 900)
