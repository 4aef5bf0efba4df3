# analysis: spectra (FFTW), dominant frequency / peak, statistics, rainflow, DEL. Offline only.
owt_library(analysis SOURCES stats.c fas.c rainflow.c summary.c LIBS owt_core PkgConfig::FFTW3)
