# analysis: spectra, statistics, rainflow (src/analysis).
owt_test(analysis_rainflow test_rainflow.c LIBS owt_analysis)
owt_test(analysis_fas test_fas.c LIBS owt_analysis)
owt_test(analysis_stats test_stats.c LIBS owt_analysis)
owt_test(analysis_expr test_expr.c LIBS owt_analysis)
# The `owt-hil analyze` command (src/app/cmd_analyze.c) on a generated CSV.
add_test(NAME analysis_cmd_analyze
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_cmd_analyze.sh $<TARGET_FILE:owt-hil>)
# tools/plot-spectra (gnuplot) renders a PNG from two generated cases.
add_test(NAME analysis_plot_spectra
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_spectra.sh $<TARGET_FILE:owt-hil>)
set_tests_properties(analysis_plot_spectra analysis_cmd_analyze PROPERTIES
  ENVIRONMENT "OWT_SOURCE_DIR=${OWT_SOURCE_DIR}")
# analyze --plot, tools/plot-spectra and tools/campbell: valid PNGs, plain-text labels, the
# Campbell plot's 1P/3P/6P told apart (issue 19); skipped (77) without gnuplot.
add_test(NAME analysis_plot COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot.py
  $<TARGET_FILE:owt-hil> ${OWT_SOURCE_DIR})
set_tests_properties(analysis_plot PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
