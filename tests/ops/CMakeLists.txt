# ops: the closed loop of owt-hil and owt-ctl, experiments, replay (src/app, src/ctl).
# The experiment file, metrics and report of `owt-hil experiment` (src/app/app_experiment.c).
owt_test(ops_experiment test_experiment.c LIBS owt_ctl owt_analysis owt_core)
target_sources(test_ops_experiment PRIVATE ${OWT_SOURCE_DIR}/src/app/app_experiment.c)
# vcan: closed loop over the bus, resim (match and divergence), canplayer + python-can on our
# logs, owt-hil replay of the shared logs (tests/ops/closed_loop.sh), one guest boot.
owt_vcan_test(ops_closed_loop ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop.sh COUNT 2 TIMEOUT 900)
# vcan: the damper matrix (--quick: off/passive/active, parked rotor in 30 m/s turbulence,
# the reduction asserted from metrics.csv) and the lock-step free decay, one guest boot.
owt_vcan_test(ops_experiment_damper ${CMAKE_CURRENT_SOURCE_DIR}/experiment.sh COUNT 1 TIMEOUT 1500)
# owt-hil replay of a log whose third line is malformed: exit 2, and (under ASan) no leak of
# the frames read before it (issue 13, item 12)
add_test(NAME ops_replay_bad_log
  COMMAND bash -c "\"$0\" replay \"$1\" --bus vcan0 --backend loop; test $? -eq 2"
          $<TARGET_FILE:owt-hil> ${CMAKE_CURRENT_SOURCE_DIR}/replay_bad.log)
# discon_set: the case folder's DISCON.IN copy, DISCON options of an experiment (issue 16)
owt_test(ops_discon_infile test_discon_infile.c LIBS owt_ctl owt_analysis owt_core)
target_sources(test_ops_discon_infile PRIVATE ${OWT_SOURCE_DIR}/src/app/app_experiment.c)
# vcan, ROSCO (OWT_ROSCO_DIR, skipped when unset): rosco_td.yaml --quick, ROSCO baseline vs
# ROSCO TD_Mode = 1 vs owt-ctl's hybrid mass damper, 60 s each: three rows, finite RMS/DEL,
# the cases labelled by their controller (issue 16)
# (label vcan; the script builds ROSCO and checks on the host, tools/vcan-run the experiment)
add_test(NAME ops_vcan_rosco_experiment
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vcan_rosco_experiment.sh ${CMAKE_BINARY_DIR})
set_tests_properties(ops_vcan_rosco_experiment PROPERTIES LABELS vcan TIMEOUT 1200
  SKIP_RETURN_CODE 77
  ENVIRONMENT "OWT_DATA_DIR=${OWT_DATA_DIR};OWT_DATA_ROOT=${OWT_SOURCE_DIR};OWT_SOURCE_DIR=${OWT_SOURCE_DIR};OWT_BUILD_DIR=${CMAKE_BINARY_DIR}")
if(OWT_ROSCO_DIR)
  set_property(TEST ops_vcan_rosco_experiment APPEND PROPERTY ENVIRONMENT
               "OWT_ROSCO_DIR=${OWT_ROSCO_DIR}")
endif()
