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
