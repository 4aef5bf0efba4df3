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
# Every library area is linked; the linker drops what no command uses.
target_link_libraries(owt-hil PRIVATE owt_analysis owt_runtime owt_ctl owt_discon owt_bus owt_can owt_aero
                      owt_struct owt_core ${MATH_LIB} Threads::Threads)
# owt-hil monitor's screen: ncurses is required (libncurses-dev, installed by
# tools/ensure-deps), so the program is the same on every machine that builds it.
find_package(Curses REQUIRED)
target_include_directories(owt-hil PRIVATE ${CURSES_INCLUDE_DIRS})
target_link_libraries(owt-hil PRIVATE ${CURSES_LIBRARIES})
set_target_properties(owt-hil PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
