# analysis: spectra (FFTW), dominant frequency / peak, statistics, rainflow, DEL. Offline only.
owt_library(analysis SOURCES stats.c fas.c psd.c rainflow.c summary.c expr.c LIBS owt_core PkgConfig::FFTW3)
