# aero: BEM rotor, wind fields (Veers, TurbSim .bts), pitch actuators.
owt_library(aero SOURCES bem.c bem_solve.c bem_residual.c bem_build.c wind.c wind_gen.c bts.c
            rng.c pitch.c
            LIBS owt_core PkgConfig::FFTW3 PkgConfig::LAPACKE)
