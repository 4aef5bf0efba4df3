# owt-hil: hardware-in-the-loop CAN emulator of the IEA 22-MW monopile offshore wind turbine.
# Each area under src/ (core, struct, aero, can, bus, runtime, analysis, app, ctl) has its own
# CMakeLists.txt declaring a static library owt_<area> (or a program); its tests are
# registered in tests/<area>/CMakeLists.txt (cmake --build build --target test_<x>).
cmake_minimum_required(VERSION 3.18)
project(owt_hil VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(OWT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(OWT_UBSAN_ONLY "Build with UndefinedBehaviorSanitizer only (usable inside the UML guest)" OFF)
option(OWT_FUZZ "Build libFuzzer targets (needs clang)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Werror -Wshadow -Wstrict-prototypes
                    -Wmissing-prototypes -Wno-unused-parameter)
# No user-controlled text ever reaches a format string: every format is a literal, checked
# against its arguments; a function that takes a format says so with
# __attribute__((format(printf, i, j))) (issue 13).
add_compile_options(-Wformat=2 -Wformat-nonliteral -Wformat-security -Werror=format-nonliteral
                    -Werror=format-security)
# GCC's snprintf truncation analysis depends on the optimisation level (the -O0 sanitizer
# build sees different "may be truncated" cases than the release build); every such call is
# bounded by its size argument, so these stay visible as warnings but do not fail the build.
add_compile_options($<$<C_COMPILER_ID:GNU>:-Wno-error=format-truncation>)
add_compile_definitions(_POSIX_C_SOURCE=200809L _DEFAULT_SOURCE OWT_VERSION="${PROJECT_VERSION}")
if(OWT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(OWT_UBSAN_ONLY)
  add_compile_options(-fsanitize=undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(SUNDIALS REQUIRED CONFIG)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
find_library(MATH_LIB m REQUIRED)
find_package(Threads REQUIRED)

set(OWT_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(OWT_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/tests/data)  # test data with its manifest (tests only)
include(CTest)
include(cmake/owt.cmake)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
# Tests that use python-can run the distribution's interpreter, which has python3-can
# (tools/deps); another python3 earlier on PATH may not.
if(EXISTS /usr/bin/python3)
  set(OWT_PYTHON /usr/bin/python3)
else()
  set(OWT_PYTHON ${Python3_EXECUTABLE})
endif()

# Areas, in dependency order (targets resolve at generate time, so order is cosmetic). Every
# area is always there: the build graph has one shape.
foreach(area core struct aero can bus runtime analysis ctl app bench)
  add_subdirectory(src/${area})
endforeach()
# Tests: tests/CMakeLists.txt and tests/<area>/CMakeLists.txt, beside their sources.
add_subdirectory(tests)

# Installed layout: the programs in bin/, the CAN matrices and the default configuration in
# share/owt-hil/ (can/, config/: the same relative layout as the source tree, so bus.yaml's
# "dbc: ../can/owt.dbc" holds), found there by owt_data_find() (include/owt/paths.h).
include(GNUInstallDirs)
install(TARGETS owt-hil owt-ctl owt-discon RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY can/ DESTINATION ${CMAKE_INSTALL_DATADIR}/owt-hil/can FILES_MATCHING PATTERN "*.dbc")
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/owt-hil/config)
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

