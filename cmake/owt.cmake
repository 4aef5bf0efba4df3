# Helpers shared by every area's CMakeLists.txt.

# owt_library(NAME SOURCES... [LIBS ...]): static library owt_NAME with the public headers.
function(owt_library name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  add_library(owt_${name} STATIC ${A_SOURCES})
  target_include_directories(owt_${name} PUBLIC ${OWT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(owt_${name} PUBLIC ${A_LIBS} ${MATH_LIB})
endfunction()

# owt_test(NAME SOURCE [LIBS ...] [LABELS ...]): a ctest target test_NAME running the executable,
# with the test-data folder (tests/data) and the source tree passed in the environment.
function(owt_test name source)
  cmake_parse_arguments(A "" "TIMEOUT" "LIBS;LABELS" ${ARGN})
  add_executable(test_${name} ${source})
  target_include_directories(test_${name} PRIVATE ${OWT_SOURCE_DIR}/include ${OWT_SOURCE_DIR}/tests)
  target_link_libraries(test_${name} PRIVATE ${A_LIBS} ${MATH_LIB})
  add_test(NAME ${name} COMMAND test_${name})
  set_tests_properties(${name} PROPERTIES
    SKIP_RETURN_CODE 77
    ENVIRONMENT "OWT_DATA_DIR=${OWT_DATA_DIR};OWT_DATA_ROOT=${OWT_SOURCE_DIR};OWT_SOURCE_DIR=${OWT_SOURCE_DIR};OWT_BUILD_DIR=${CMAKE_BINARY_DIR}")
  if(A_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${A_LABELS}")
  endif()
  if(A_TIMEOUT)
    set_tests_properties(${name} PROPERTIES TIMEOUT ${A_TIMEOUT})
  endif()
endfunction()

# owt_vcan_test(NAME SCRIPT [COUNT n]): a bus test run through tools/vcan-run on real vcan
# interfaces (native where the kernel has CAN, else a User-Mode Linux guest). Label "vcan".
# TIMEOUT (default 600 s) is ctest's and the guest's (vcan-run --timeout).
function(owt_vcan_test name script)
  cmake_parse_arguments(A "" "COUNT;TIMEOUT" "" ${ARGN})
  if(NOT A_COUNT)
    set(A_COUNT 1)
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 600)
  endif()
  add_test(NAME ${name}
    COMMAND ${OWT_SOURCE_DIR}/tools/vcan-run -n ${A_COUNT} --timeout ${A_TIMEOUT} --
    bash ${script} ${CMAKE_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES LABELS vcan TIMEOUT ${A_TIMEOUT} SKIP_RETURN_CODE 77
    ENVIRONMENT "OWT_DATA_DIR=${OWT_DATA_DIR};OWT_DATA_ROOT=${OWT_SOURCE_DIR};OWT_SOURCE_DIR=${OWT_SOURCE_DIR};OWT_BUILD_DIR=${CMAKE_BINARY_DIR}")
endfunction()
