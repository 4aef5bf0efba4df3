# The 12 cases of dlc12.yaml (3 speeds x 2 seeds x 2 foundations, 60 s) closed with owt-ctl's
# law (pitch on the IEA-22 schedule of the filtered hub wind, active tower damper of
# ctl_aero.yaml), lock-step at 50 ms. In process by default; `--bus vcan0` runs every case as
# owt-hil run + owt-ctl on the bus (the throughput comparison of BENCHMARKS.md).
sweep:
  title: "DLC 1.2-like set with owt-ctl: 3 speeds x 2 seeds x 2 foundations, 60 s, lock-step 50 ms"
  emulator_config: ../default.yaml
  controller: owt-ctl
  controller_config: ../experiments/ctl_aero.yaml
  bus_config: ../experiments/bus_lockstep50.yaml
  duration_s: 60
  dt_s: 0.05
  settle_s: 10
  iec_class: I
  # RK4 at 50 ms, as dlc12.yaml (the 3-stage default damps the 4.6 Hz pile modes at this
  # step: docs/model.md section 6)
  set: [simulation.use_aero=true, simulation.integrator=arkode-erk,
        simulation.integrator_dt_s=0.05, wind.kind=turbulent, wind.duration_s=70, wind.dt_s=0.1,
        wind.grid_points_count=7, turbine.damper.enabled=true]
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
