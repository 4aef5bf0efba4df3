owt_library(core SOURCES err.c cfg.c csv.c paths.c quantities.c units.c out.c LIBS PkgConfig::YAML)
owt_test(cfg ${OWT_SOURCE_DIR}/tests/core/test_cfg.c LIBS owt_core)
owt_test(err ${OWT_SOURCE_DIR}/tests/core/test_err.c LIBS owt_core)
owt_test(interp ${OWT_SOURCE_DIR}/tests/core/test_interp.c LIBS owt_core)
owt_test(units ${OWT_SOURCE_DIR}/tests/core/test_units.c LIBS owt_core)
owt_test(quantities ${OWT_SOURCE_DIR}/tests/core/test_quantities.c LIBS owt_core)
owt_test(out ${OWT_SOURCE_DIR}/tests/core/test_out.c LIBS owt_core)
# Includes may also come from the project's configuration directory (paper/ and bench
# configurations include ../turbine.yaml): found at run time (owt/paths.h), $OWT_CONFIG_ROOT
# overrides it; nothing is compiled in, so the installed tree works the same.
