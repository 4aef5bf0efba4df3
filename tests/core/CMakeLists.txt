# core: errors, configuration, interpolation, units, quantities, input and output files
# (src/core).
owt_test(cfg test_cfg.c LIBS owt_core)
owt_test(err test_err.c LIBS owt_core)
owt_test(interp test_interp.c LIBS owt_core)
owt_test(units test_units.c LIBS owt_core)
owt_test(quantities test_quantities.c LIBS owt_core)
owt_test(out test_out.c LIBS owt_core)
owt_test(file test_file.c LIBS owt_core)
