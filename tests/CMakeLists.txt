# Every test is registered here or in tests/<area>/CMakeLists.txt, beside its sources; the
# libraries and programs are declared in src/<area>/ (all of them, always).
foreach(area core struct aero can bus analysis app ctl ops fuzz bench paper)
  add_subdirectory(${area})
endforeach()

# The repository stands alone: test data listed with source and license, no path outside it.
add_test(NAME data_manifest COMMAND ${Python3_EXECUTABLE} ${OWT_SOURCE_DIR}/tools/check-data)

# No source file above 800 lines, no function above 120 (issue 14), but those listed with a
# reason in tools/size-allow.txt.
add_test(NAME size_check COMMAND ${Python3_EXECUTABLE} ${OWT_SOURCE_DIR}/tools/size-check)
