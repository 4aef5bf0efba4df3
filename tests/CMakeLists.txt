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

# tools/lint fails on a planted defect (a misformatted file, clang-tidy findings in a test the
# build does not compile and inside a CHECK, a cppcheck finding in a test; a temporary tree of
# five files) and passes the clean one: a lint step that checks nothing is caught. Skipped
# when clang-format, clang-tidy or cppcheck is absent. A few CPU-s.
add_test(NAME lint_selftest COMMAND bash ${OWT_SOURCE_DIR}/tools/lint-selftest)
set_tests_properties(lint_selftest PROPERTIES LABELS lint SKIP_RETURN_CODE 77 TIMEOUT 300)
