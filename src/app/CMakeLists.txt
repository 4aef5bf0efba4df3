# owt-hil: one program, one subcommand per src/app/cmd_<name>.c. The dispatch table is
# generated from the file names, so adding a command touches no shared file.
file(GLOB OWT_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.c)
list(SORT OWT_CMD_SOURCES)
set(OWT_CMD_TABLE "")
foreach(src ${OWT_CMD_SOURCES})
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "^cmd_" "" cmd ${stem})
  string(APPEND OWT_CMD_TABLE "X(${cmd})\n")
endforeach()
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/cmd_table.h CONTENT "${OWT_CMD_TABLE}")
file(GLOB OWT_APP_HELPERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app_*.c)
add_executable(owt-hil owt_hil.c ${OWT_CMD_SOURCES} ${OWT_APP_HELPERS})
target_include_directories(owt-hil PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
# Every library area that exists is linked; the linker drops what no command uses.
foreach(lib owt_analysis owt_bus owt_can owt_aero owt_struct owt_core)
  if(TARGET ${lib})
    target_link_libraries(owt-hil PRIVATE ${lib})
  endif()
endforeach()
target_link_libraries(owt-hil PRIVATE ${MATH_LIB} Threads::Threads)
# owt-hil monitor's screen (libncurses-dev); without it monitor prints plain text only
find_package(Curses QUIET)
if(CURSES_FOUND)
  target_compile_definitions(owt-hil PRIVATE OWT_HAVE_CURSES=1)
  target_include_directories(owt-hil PRIVATE ${CURSES_INCLUDE_DIRS})
  target_link_libraries(owt-hil PRIVATE ${CURSES_LIBRARIES})
endif()
set_target_properties(owt-hil PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The table of hostile inputs (issue 13): >= 100 malformed configurations, tables, DBCs,
# logs, command lines and output paths, each with its exit status, a phrase of its message
# and no output left half-written (tests/app/malformed.py; -v lists every row).
add_test(NAME app_malformed COMMAND ${Python3_EXECUTABLE} ${OWT_SOURCE_DIR}/tests/app/malformed.py
         $<TARGET_FILE:owt-hil> ${OWT_SOURCE_DIR})
set_tests_properties(app_malformed PROPERTIES TIMEOUT 900)
# dbc show/encode/decode against can-utils formats, python-can's ASC writer and csv (issue 19)
add_test(NAME app_dbc_cli COMMAND ${OWT_PYTHON} ${OWT_SOURCE_DIR}/tests/app/dbc_cli.py
         $<TARGET_FILE:owt-hil> ${OWT_SOURCE_DIR})
set_tests_properties(app_dbc_cli PROPERTIES TIMEOUT 300)
# --help on every subcommand, help CMD, --version from project(VERSION) (issue 19)
add_test(NAME app_cli COMMAND sh ${OWT_SOURCE_DIR}/tests/app/cli.sh $<TARGET_FILE:owt-hil>
         ${CMAKE_BINARY_DIR}/owt-ctl ${OWT_SOURCE_DIR})
# one row per line of issue 19's "found" list (done rows must pass, open rows must still fail)
add_test(NAME app_found19 COMMAND ${OWT_PYTHON} ${OWT_SOURCE_DIR}/tests/app/found19.py
         $<TARGET_FILE:owt-hil> ${OWT_SOURCE_DIR})
set_tests_properties(app_found19 PROPERTIES TIMEOUT 300)
# owt-hil sweep (issue 17): aggregation against closed forms (rainflow DEL of a sine and of the
# ASTM E1049 example, Rayleigh weights, a lifetime DEL by hand), and the 12-case table with
# --jobs 1 / --jobs 2 / case by case, bit for bit (tests/app/sweep.sh)
owt_test(app_sweep_agg ${OWT_SOURCE_DIR}/tests/app/test_sweep_agg.c LIBS owt_analysis owt_core)
target_sources(test_app_sweep_agg PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app_sweep.c)
add_test(NAME app_sweep COMMAND bash ${OWT_SOURCE_DIR}/tests/app/sweep.sh $<TARGET_FILE:owt-hil>
         ${OWT_SOURCE_DIR})
set_tests_properties(app_sweep PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
# the in-process closed loop equals the two-process lock-step run over vcan0 (issue 17)
owt_vcan_test(app_sweep_vcan ${OWT_SOURCE_DIR}/tests/app/sweep_vcan.sh COUNT 1 TIMEOUT 900)
# --slurm on a one-node cluster started from a temporary folder (munged, slurmctld, slurmd):
# the array + afterok aggregation equals --jobs 2 byte for byte; skipped without Slurm/MUNGE
add_test(NAME app_sweep_slurm COMMAND bash ${OWT_SOURCE_DIR}/tests/app/sweep_slurm.sh
         $<TARGET_FILE:owt-hil> ${OWT_SOURCE_DIR})
set_tests_properties(app_sweep_slurm PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
# SIGINT/SIGTERM of sim and wind leave no .part (issue 17)
add_test(NAME app_signal_part COMMAND bash ${OWT_SOURCE_DIR}/tests/app/signal_part.sh $<TARGET_FILE:owt-hil>)
