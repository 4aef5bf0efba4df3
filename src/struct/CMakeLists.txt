# owt_struct: structural model, soil p-y springs, waves, integrators, modal analysis, simulator.
owt_library(struct SOURCES model.c model_kin.c model_rhs.c model_tab.c model_out.c model_cfg.c modal.c sim.c soil.c wave.c
  integ.c integ_rk4.c integ_erk3.c integ_sun.c integ_arkode.c integ_cvode.c
  LIBS owt_aero owt_core SUNDIALS::arkode_shared SUNDIALS::cvode_shared
  SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
  PkgConfig::LAPACKE PkgConfig::FFTW3)
