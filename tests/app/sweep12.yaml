# tests/app/sweep.sh (and sweep_slurm.sh): the 12-case table of config/sweeps/dlc12.yaml:
# 3 mean wind speeds x 2 turbulence seeds x 2 soils, 60 s
# each: the paper's turbine (config/paper/paper.yaml: regular wave H 4 m / T 12 s, the BEM rotor
# turning at the steady-state schedule's speed and pitch for the mean speed, IEC class A
# turbulence) on its silty clay with c_u 70 kPa and on the weaker c_u 60 kPa clay of its
# Fig. 8b (paper_cu60.yaml); no controller, so every case is
# `owt-hil sim --config cases/NAME/case.yaml`. Coarse for speed: RK4 at 50 ms, 7 x 7 points.
sweep:
  title: "DLC 1.2-like fatigue set: 3 speeds x 2 seeds x 2 soils, 60 s"
  emulator_config: ../../config/paper/paper.yaml
  controller: none
  duration_s: 60
  dt_s: 0.05
  settle_s: 10
  iec_class: I                      # V_ave = 10 m/s for the Rayleigh weights
  set: [simulation.integrator_dt_s=0.05, wind.duration_s=70, wind.dt_s=0.1,
        wind.grid_points_count=7]
  factors:
    - name: wind
      options:
        - {name: v8, set: [wind.hub_speed_mps=8, simulation.schedule_wind_mps=8]}
        - {name: v12, set: [wind.hub_speed_mps=12, simulation.schedule_wind_mps=12]}
        - {name: v18, set: [wind.hub_speed_mps=18, simulation.schedule_wind_mps=18]}
    - {name: seed, key: wind.turb_seed, values: [1, 2]}
    - name: soil
      options:
        - {name: cu70, emulator_config: ../../config/paper/paper.yaml}
        - {name: cu60, emulator_config: ../../config/paper/paper_cu60.yaml}
