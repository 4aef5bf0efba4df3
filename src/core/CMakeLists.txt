owt_library(core SOURCES err.c cfg.c csv.c paths.c LIBS PkgConfig::YAML)
owt_test(cfg ${OWT_SOURCE_DIR}/tests/core/test_cfg.c LIBS owt_core)
