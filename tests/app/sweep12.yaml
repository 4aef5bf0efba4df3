# tests/app/sweep.sh: the 12-case table of issue 17 (config/sweeps/dlc12.yaml, the same cases):
# 60 s each, the operating rotor (pitch and speed from the steady-state schedule at the mean
# speed) in IEC class A turbulence with the paper's regular wave; no controller (the plant
# alone), so every case is `owt-hil sim --config cases/NAME/case.yaml`.
sweep:
  title: "DLC 1.2-like fatigue set: 3 speeds x 2 seeds x 2 foundations, 60 s"
  emulator_config: ../../config/default.yaml
  controller: none
  duration_s: 60
  dt_s: 0.05
  settle_s: 10
  iec_class: I                      # V_ave = 10 m/s for the Rayleigh weights
  set: [simulation.use_aero=true, simulation.integrator_dt_s=0.05, wind.kind=turbulent,
        wind.duration_s=70, wind.dt_s=0.1, wind.grid_points_count=7]
  factors:
    - name: wind
      options:
        - {name: v8, set: [wind.hub_speed_mps=8, simulation.schedule_wind_mps=8]}
        - {name: v12, set: [wind.hub_speed_mps=12, simulation.schedule_wind_mps=12]}
        - {name: v18, set: [wind.hub_speed_mps=18, simulation.schedule_wind_mps=18]}
    - {name: seed, key: wind.turb_seed, values: [1, 2]}
    - name: soil
      options:
        - {name: spi}
        - {name: fixed, set: [simulation.fixed_base=true]}
