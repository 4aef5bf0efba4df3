# analysis: spectra (FFTW), dominant frequency / peak, statistics, rainflow, DEL. Offline only.
owt_library(analysis SOURCES stats.c fas.c rainflow.c summary.c LIBS owt_core PkgConfig::FFTW3)
owt_test(analysis_rainflow ${OWT_SOURCE_DIR}/tests/analysis/test_rainflow.c LIBS owt_analysis)
owt_test(analysis_fas ${OWT_SOURCE_DIR}/tests/analysis/test_fas.c LIBS owt_analysis)
owt_test(analysis_stats ${OWT_SOURCE_DIR}/tests/analysis/test_stats.c LIBS owt_analysis)
# The `owt-hil analyze` command (src/app/cmd_analyze.c) on a generated CSV.
add_test(NAME analysis_cmd_analyze
  COMMAND sh ${OWT_SOURCE_DIR}/tests/analysis/test_cmd_analyze.sh $<TARGET_FILE:owt-hil>)
# tools/plot-spectra (gnuplot) renders a PNG from two generated cases.
add_test(NAME analysis_plot_spectra
  COMMAND sh ${OWT_SOURCE_DIR}/tests/analysis/test_plot_spectra.sh $<TARGET_FILE:owt-hil>)
set_tests_properties(analysis_plot_spectra analysis_cmd_analyze PROPERTIES
  ENVIRONMENT "OWT_SOURCE_DIR=${OWT_SOURCE_DIR}")
