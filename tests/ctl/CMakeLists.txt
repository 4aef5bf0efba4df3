# ctl: the control laws and the controller's side of the bus (src/ctl).
owt_test(ctl_laws test_ctl.c LIBS owt_ctl owt_core)
# The bus side against the real emulator runtime on the loopback backend (the bus area's toy
# plant, test DBC and mapping from tests/bus).
owt_test(ctl_link test_link.c LIBS owt_ctl owt_runtime owt_bus owt_can owt_core)
# lock-step over a lossy loopback bus: retries, duplicates, bit-identical outputs
owt_test(ctl_link_loss test_link_loss.c LIBS owt_ctl owt_runtime owt_bus owt_can owt_core)

# the first-SYNC re-send back-off of owt-ctl and owt-discon (src/ctl/ecu_args.c), counted
owt_test(ctl_backoff test_backoff.c LIBS owt_core)
target_sources(test_ctl_backoff PRIVATE ${OWT_SOURCE_DIR}/src/ctl/ecu_args.c)
target_include_directories(test_ctl_backoff PRIVATE ${OWT_SOURCE_DIR}/src/ctl)
# the lock-step master's wait for an answer of owt-ctl and owt-discon (src/ctl/ecu_bus.c) on
# the loop backend: re-sends counted, given up after --retries, the hook's and bus's codes
owt_test(ctl_answer test_answer.c LIBS owt_runtime owt_bus owt_core)
target_sources(test_ctl_answer PRIVATE ${OWT_SOURCE_DIR}/src/ctl/ecu_bus.c
               ${OWT_SOURCE_DIR}/src/ctl/ecu_args.c)
target_include_directories(test_ctl_answer PRIVATE ${OWT_SOURCE_DIR}/src/ctl)

# The DISCON host (owt/discon.h) with the test controller library it is tested with.
add_library(discon_test SHARED discon_test_lib.c)
target_link_libraries(discon_test PRIVATE ${MATH_LIB})
set_target_properties(discon_test PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      C_VISIBILITY_PRESET hidden)
owt_test(discon test_discon.c LIBS owt_discon owt_core)
target_compile_definitions(test_discon PRIVATE DISCON_TEST_LIB="$<TARGET_FILE:discon_test>")
add_dependencies(test_discon discon_test)
# owt-hil sim --discon with the test library: settling at 15 m/s, the controller period,
# warning and failure modes (safe state, exit 1)
add_test(NAME discon_sim COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/discon_sim.sh
         $<TARGET_FILE:owt-hil> $<TARGET_FILE:discon_test>)
set_tests_properties(discon_sim PROPERTIES TIMEOUT 600
  ENVIRONMENT "OWT_DATA_ROOT=${OWT_SOURCE_DIR}")
# vcan: owt-discon in lock-step, bit-identical with sim --discon (classic and FD), resim,
# the failure mode's safe state (tests/ctl/vcan_discon.sh), one guest boot
owt_vcan_test(ctl_vcan_discon ${CMAKE_CURRENT_SOURCE_DIR}/vcan_discon.sh COUNT 1 TIMEOUT 900)
# ROSCO 2.10.1 (built from OWT_ROSCO_DIR, which only .ci/run sets; skipped when unset): the
# IEA-22 cases over vcan in lock-step, three at once in each of two guests,
# ROSCO_CASE_S simulated seconds each (default 180 in ctest; 600 for issue 16's full check:
# docs/controllers.md 6), with the in-process identity check and resim of one case. Label
# vcan, but not through owt_vcan_test: the script runs on the host and starts the guest
# (tools/vcan-run) for the bus runs alone (docs/controllers.md 6, where the time goes).
set(OWT_ROSCO_DIR "" CACHE PATH "ROSCO source tree for the optional ROSCO tests (empty: $ENV{OWT_ROSCO_DIR})")
add_test(NAME ctl_vcan_rosco COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vcan_rosco.sh ${CMAKE_BINARY_DIR})
set_tests_properties(ctl_vcan_rosco PROPERTIES LABELS vcan TIMEOUT 1800 SKIP_RETURN_CODE 77
  ENVIRONMENT "OWT_DATA_DIR=${OWT_DATA_DIR};OWT_DATA_ROOT=${OWT_SOURCE_DIR};OWT_SOURCE_DIR=${OWT_SOURCE_DIR};OWT_BUILD_DIR=${CMAKE_BINARY_DIR}")
if(OWT_ROSCO_DIR)
  set_property(TEST ctl_vcan_rosco APPEND PROPERTY ENVIRONMENT "OWT_ROSCO_DIR=${OWT_ROSCO_DIR}")
endif()
