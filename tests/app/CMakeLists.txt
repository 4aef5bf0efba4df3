# app: the owt-hil program end to end (src/app).
# The table of hostile inputs (issue 13): >= 100 malformed configurations, tables, DBCs,
# logs, command lines and output paths, each with its exit status, a phrase of its message
# and no output left half-written (tests/app/malformed.py; -v lists every row).
add_test(NAME app_malformed COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/malformed.py
         $<TARGET_FILE:owt-hil> ${OWT_SOURCE_DIR})
set_tests_properties(app_malformed PROPERTIES TIMEOUT 900)
# dbc show/encode/decode against can-utils formats, python-can's ASC writer and csv (issue 19)
add_test(NAME app_dbc_cli COMMAND ${OWT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/dbc_cli.py
         $<TARGET_FILE:owt-hil> ${OWT_SOURCE_DIR})
set_tests_properties(app_dbc_cli PROPERTIES TIMEOUT 300)
# --help on every subcommand, help CMD, --version from project(VERSION) (issue 19)
add_test(NAME app_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh $<TARGET_FILE:owt-hil>
         $<TARGET_FILE:owt-ctl> ${OWT_SOURCE_DIR})
# one row per line of issue 19's "found" list (done rows must pass, open rows must still fail)
add_test(NAME app_found19 COMMAND ${OWT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/found19.py
         $<TARGET_FILE:owt-hil> ${OWT_SOURCE_DIR})
set_tests_properties(app_found19 PROPERTIES TIMEOUT 300)
# owt-hil sweep (issue 17): aggregation against closed forms (rainflow DEL of a sine and of the
# ASTM E1049 example, Rayleigh weights, a lifetime DEL by hand), and the 12-case table with
# --jobs 1 / --jobs 2 / case by case, bit for bit (tests/app/sweep.sh)
owt_test(app_sweep_agg test_sweep_agg.c LIBS owt_analysis owt_core)
target_sources(test_app_sweep_agg PRIVATE ${OWT_SOURCE_DIR}/src/app/app_sweep.c
               ${OWT_SOURCE_DIR}/src/app/app_sweep_agg.c)
add_test(NAME app_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep.sh $<TARGET_FILE:owt-hil>
         ${OWT_SOURCE_DIR})
set_tests_properties(app_sweep PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
# the in-process closed loop equals the two-process lock-step run over vcan0 (issue 17)
owt_vcan_test(app_sweep_vcan ${CMAKE_CURRENT_SOURCE_DIR}/sweep_vcan.sh COUNT 1 TIMEOUT 900)
# --slurm on a one-node cluster started from a temporary folder (munged, slurmctld, slurmd):
# the array + afterok aggregation equals --jobs 2 byte for byte; skipped without Slurm/MUNGE
add_test(NAME app_sweep_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_slurm.sh
         $<TARGET_FILE:owt-hil> ${OWT_SOURCE_DIR})
set_tests_properties(app_sweep_slurm PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
# SIGINT/SIGTERM of sim and wind leave no .part (issue 17)
add_test(NAME app_signal_part COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/signal_part.sh $<TARGET_FILE:owt-hil>)
# controller: discon (the DISCON host of issue 16) in a sweep: --jobs independent, case.yaml re-run
add_test(NAME app_sweep_discon COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_discon.sh
         $<TARGET_FILE:owt-hil> $<TARGET_FILE:discon_test>)
set_tests_properties(app_sweep_discon PROPERTIES TIMEOUT 600)
# the ASC writer (replay --out FILE.asc, run --log FILE.asc) read back by python-can (issue 19)
add_test(NAME app_asc_log COMMAND ${OWT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/asc_log.py
         $<TARGET_FILE:owt-hil> ${OWT_SOURCE_DIR})
set_tests_properties(app_asc_log PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
# every option of the docs' synopses (docs/*.md, README.md) is known to that command's --help (issue 19)
add_test(NAME app_synopses COMMAND ${OWT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/synopses.py
         $<TARGET_FILE:owt-hil> ${CMAKE_BINARY_DIR}/owt-ctl ${OWT_SOURCE_DIR})
# owt-hil test (issue 21): procedures built to pass and to fail, deciding times and values,
# JUnit through xml.etree, a parse error's file:line:column, the shipped config/tests/ procedure
add_test(NAME app_procedure COMMAND ${OWT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/procedure.py
         $<TARGET_FILE:owt-hil> ${OWT_SOURCE_DIR} $<TARGET_FILE:discon_test>)
set_tests_properties(app_procedure PROPERTIES TIMEOUT 300)
# owt-hil test over vcan0 (one guest boot): --controller external with owt-ctl started by the
# script, and --controller discon: the same verdicts and logs as in process; failed logs
# resim (tests/app/procedure_vcan.sh)
owt_vcan_test(app_procedure_vcan ${CMAKE_CURRENT_SOURCE_DIR}/procedure_vcan.sh COUNT 1 TIMEOUT 300)
# the whole shipped suite config/tests/ over vcan0 against in process: verdicts, deciding
# values, JUnit and logs identical (tests/app/procedure_vcan_suite.sh; 2.5-3 min in the UML
# guest: label "long" besides "vcan", ctest -LE long leaves it out)
owt_vcan_test(app_procedure_vcan_suite ${CMAKE_CURRENT_SOURCE_DIR}/procedure_vcan_suite.sh COUNT 1 TIMEOUT 900)
set_property(TEST app_procedure_vcan_suite APPEND PROPERTY LABELS long)
# every corpus log (tests/data/can/logs) in every format decodes to python-can's bytes (issue 19)
add_test(NAME app_decode_corpus COMMAND ${OWT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/decode_corpus.py
  $<TARGET_FILE:owt-hil> ${OWT_SOURCE_DIR})
set_tests_properties(app_decode_corpus PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
# Every shipped configuration (config/, src/bench/) read by its command's reader with no
# unknown key; a key planted in a copy of each kind: file, line and key, owt-hil exit 2.
owt_test(app_config_keys test_config_keys.c LABELS unit
         LIBS owt_ctl owt_runtime owt_struct owt_aero owt_can owt_bus owt_analysis owt_core)
target_sources(test_app_config_keys PRIVATE ${OWT_SOURCE_DIR}/src/app/app_experiment.c
               ${OWT_SOURCE_DIR}/src/app/app_sweep.c ${OWT_SOURCE_DIR}/src/app/app_test_load.c
               ${OWT_SOURCE_DIR}/src/app/app_loop.c ${OWT_SOURCE_DIR}/src/app/app_bus_files.c)
add_dependencies(test_app_config_keys owt-hil)
