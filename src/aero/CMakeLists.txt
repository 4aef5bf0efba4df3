# aero: BEM rotor, wind fields (Veers, TurbSim .bts), pitch actuators.
owt_library(aero SOURCES bem.c wind.c wind_gen.c bts.c rng.c pitch.c
            LIBS owt_core PkgConfig::FFTW3 PkgConfig::LAPACKE)
owt_test(aero_bem ${OWT_SOURCE_DIR}/tests/aero/test_aero_bem.c LIBS owt_aero TIMEOUT 60)
owt_test(aero_wind ${OWT_SOURCE_DIR}/tests/aero/test_aero_wind.c LIBS owt_aero TIMEOUT 60)
owt_test(aero_pitch ${OWT_SOURCE_DIR}/tests/aero/test_aero_pitch.c LIBS owt_aero)
