# tests/app/sweep_vcan.sh: one closed-loop case, in process and over vcan0 (two processes)
# hybrid mass damper of docs/experiments.md, damper off and active; owt-ctl's law closed in
# lock-step in process through the loop backend (or over a bus with --bus IFACE).
sweep:
  title: "Parked in 30 m/s turbulence: tuned mass damper, actuator off vs active"
  emulator_config: ../../config/default.yaml
  controller: owt-ctl
  controller_config: ../../config/experiments/ctl_hmd.yaml
  bus_config: ../../config/experiments/bus_lockstep50.yaml
  duration_s: 20
  dt_s: 0.05
  settle_s: 5
  set: [simulation.integrator_dt_s=0.01, simulation.use_aero=true, wind.kind=turbulent,
        wind.duration_s=40, wind.dt_s=0.1, wind.turb_seed=1, wind.hub_speed_mps=30,
        wind.grid_points_count=7, simulation.rotor_speed_rpm=0, simulation.pitch_deg=90,
        soil.damping_ratio=0.008, simulation.soil_omega1_radps=0.83427,
        turbine.damper.enabled=true, turbine.damper.stiffness_Npm=13636,
        turbine.damper.damping_Nspm=2026]
  factors:
    - {name: ctl, key: ctl.damper.mode, values: [active]}
