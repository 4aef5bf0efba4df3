# core: errors, configuration (YAML), CSV tables, paths, quantities, units, output files.
# Includes may also come from the project's configuration directory (paper/ and bench
# configurations include ../turbine.yaml): found at run time (owt/paths.h), $OWT_CONFIG_ROOT
# overrides it; nothing is compiled in, so the installed tree works the same.
owt_library(core SOURCES err.c cfg.c cfg_yaml.c cfg_get.c csv.c file.c paths.c quantities.c units.c out.c LIBS PkgConfig::YAML)
